#pragma once
// Writers of small map files for the loader tests (PNG, PGM, .npy), independent of the code under
// test, and a fixture with a temporary folder.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "bigha/core/map_io.hpp"

namespace bigha::test {

namespace fs = std::filesystem;

inline std::string data_path(const std::string& relative) { return std::string(BIGHA_DATA_DIR) + "/maps/" + relative; }

inline std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The message of the MapLoadError that f throws, or a note that it threw nothing.
inline std::string load_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const MapLoadError& e) {
    return e.what();
  }
  return "<no MapLoadError thrown>";
}

// Bytes from integers, so that no string literal is cut short at a NUL.
inline std::string B(std::initializer_list<int> values) {
  std::string out;
  for (int v : values) out += static_cast<char>(v);
  return out;
}

// --- Writers for files the tests need -------------------------------------------------------------

// A minimal PNG encoder (stored zlib blocks, filter 0), independent of the code under test.
class PngBuilder {
 public:
  static std::string encode(uint32_t width, uint32_t height, int bit_depth, int colour_type, const std::string& raw_rows,
                            const std::string& palette = "") {
    std::string png("\x89PNG\r\n\x1a\n", 8);
    std::string ihdr = be32(width) + be32(height);
    ihdr += static_cast<char>(bit_depth);
    ihdr += static_cast<char>(colour_type);
    ihdr += std::string(3, '\0');
    png += chunk("IHDR", ihdr);
    if (!palette.empty()) png += chunk("PLTE", palette);
    png += chunk("IDAT", zlib_stored(raw_rows));
    png += chunk("IEND", "");
    return png;
  }
  // Rows of samples with a filter-type-0 byte in front of each.
  static std::string rows(const std::vector<std::string>& lines) {
    std::string out;
    for (const auto& l : lines) out += '\0' + l;
    return out;
  }

 private:
  static std::string be32(uint32_t v) {
    return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8), static_cast<char>(v)};
  }
  static uint32_t crc32(const std::string& bytes) {
    uint32_t crc = 0xffffffffu;
    for (unsigned char b : bytes) {
      crc ^= b;
      for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
    }
    return crc ^ 0xffffffffu;
  }
  static std::string chunk(const std::string& type, const std::string& data) {
    return be32(static_cast<uint32_t>(data.size())) + type + data + be32(crc32(type + data));
  }
  static std::string zlib_stored(const std::string& data) {
    std::string out("\x78\x01", 2);
    std::size_t pos = 0;
    do {
      const std::size_t n = std::min<std::size_t>(65535, data.size() - pos);
      const bool last = pos + n == data.size();
      out += static_cast<char>(last ? 1 : 0);
      out += static_cast<char>(n & 0xff);
      out += static_cast<char>(n >> 8);
      out += static_cast<char>(~n & 0xff);
      out += static_cast<char>((~n >> 8) & 0xff);
      out += data.substr(pos, n);
      pos += n;
    } while (pos < data.size());
    uint32_t a = 1, b = 0;
    for (unsigned char c : data) {
      a = (a + c) % 65521;
      b = (b + a) % 65521;
    }
    return out + be32((b << 16) | a);
  }
};

// An .npy file: magic, version, header padded to a multiple of 64 bytes, then the raw data.
inline std::string npy_bytes(const std::string& descr, bool fortran, const std::string& shape, const std::string& data,
                      int major_version = 1) {
  std::string dict = "{'descr': '" + descr + "', 'fortran_order': " + (fortran ? "True" : "False") +
                     ", 'shape': " + shape + ", }";
  const std::size_t prefix = major_version == 1 ? 10 : 12;
  while ((prefix + dict.size() + 1) % 64 != 0) dict += ' ';
  dict += '\n';
  std::string out("\x93NUMPY", 6);
  out += static_cast<char>(major_version);
  out += '\0';
  const std::size_t n = dict.size();
  out += static_cast<char>(n & 0xff);
  out += static_cast<char>((n >> 8) & 0xff);
  if (major_version != 1) out += std::string(2, '\0');
  return out + dict + data;
}

template <typename T>
std::string raw(const std::vector<T>& values) {
  return std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
}

// A test with its own temporary folder for the files it writes.
class MapFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::random_device rd;
    dir_ = fs::temp_directory_path() /
           ("bigha_map_test_" + std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()) + "_" +
            std::to_string(rd()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& bytes) {
    const std::string path = (dir_ / name).string();
    std::ofstream out(path, std::ios::binary);
    out << bytes;
    return path;
  }

  fs::path dir_;
};

// A binary PGM (P5) with comments in its header.
inline std::string pgm(int width, int height, const std::string& pixels) {
  return "P5\n# written by a test\n" + std::to_string(width) + " " + std::to_string(height) + "\n# max\n255\n" + pixels;
}

}  // namespace bigha::test
