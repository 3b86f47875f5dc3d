// The source of a precompiled-header donor (tests/pch.cmake): it compiles the family's headers once;
// the test executables of the family reuse that PCH. Nothing else is in it.
