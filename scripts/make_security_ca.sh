#!/usr/bin/env bash
# Makes a test PKI for bigha's DDS Security secure mode (`bighad --security DIR`, `bigha ... --security DIR`):
#
#   OUTDIR/<role>/{identity_ca.pem, permissions_ca.pem, governance.p7s, permissions.p7s, cert.pem, key.pem}
#
# for the roles
#   daemon   bighad: reads requests, cancels and maps; writes solutions, statuses and its daemon status
#   planner  a planning client: writes requests and cancels; reads solutions, statuses, daemon statuses
#   planner2 a second planner (another subject): it must never see or touch the first one's requests
#   mapper   a map publisher: writes maps; reads daemon statuses (publish_map waits for the daemons there)
#   mapper2  a second map publisher: it must not take over the first one's maps
#   rogue    an outsider with a complete PKI of its own: a certificate of another, unrelated CA that
#            also signs its copy of the governance and a permissions document granting it every bigha
#            topic. It starts and may create every endpoint locally, but the real participants refuse
#            to authenticate it, so it never matches them.
# The CAs' keys stay in OUTDIR/ca/. Everything is EC prime256v1 with SHA-256 signatures. Governance and
# permissions are S/MIME documents signed by the permissions CA (what Fast DDS's Access-Permissions
# plugin reads). Test material only: never use these keys outside tests.
#
# usage: scripts/make_security_ca.sh OUTDIR
# Idempotent and quiet: an OUTDIR made by this same script is left alone (well under a second);
# otherwise it is made again from scratch (about 0.5 s), refusing a non-empty folder it did not make.
# Prints nothing unless it fails.
set -euo pipefail

if [ $# -ne 1 ] || [ -z "$1" ]; then
  echo "usage: $0 OUTDIR" >&2
  exit 2
fi
OUT=$1
ROLES=(daemon planner planner2 mapper mapper2 rogue)
FILES=(identity_ca.pem permissions_ca.pem governance.p7s permissions.p7s cert.pem key.pem)
SCRIPT_HASH=$(sha256sum "${BASH_SOURCE[0]}" | cut -d' ' -f1)

complete() {
  [ -f "$OUT/ca/.made-by" ] && [ "$(cat "$OUT/ca/.made-by")" = "$SCRIPT_HASH" ] || return 1
  local role file
  for role in "${ROLES[@]}"; do
    for file in "${FILES[@]}"; do [ -s "$OUT/$role/$file" ] || return 1; done
  done
}
if complete; then exit 0; fi

command -v openssl >/dev/null || { echo "$0: openssl is not installed (scripts/setup.sh installs it)" >&2; exit 1; }
LOG=$(mktemp)
trap 'rm -f "$LOG"' EXIT
# Runs openssl quietly; on failure shows what it said.
ossl() {
  if ! openssl "$@" >"$LOG" 2>&1; then
    echo "$0: openssl $1 failed:" >&2
    cat "$LOG" >&2
    exit 1
  fi
}

# Made again from scratch, but never over a folder of something else.
if [ -e "$OUT" ] && [ ! -f "$OUT/ca/.made-by" ] && [ -n "$(ls -A "$OUT" 2>/dev/null)" ]; then
  echo "$0: $OUT exists and was not made by this script; remove it or name another OUTDIR" >&2
  exit 1
fi
rm -rf "$OUT"
mkdir -p "$OUT/ca"
chmod 700 "$OUT/ca"
echo '*' >"$OUT/.gitignore"  # keys are never committed, wherever OUTDIR is
CA=$OUT/ca
umask 077

# Fast DDS checks identities with X509_V_FLAG_X509_STRICT: CA certificates need a critical
# basicConstraints, keyUsage and key identifiers; leaf certificates an authority key identifier.
# digitalSignature on the permissions CA: it signs the S/MIME documents itself.
cat >"$CA/openssl.cnf" <<'EOF'
[ req ]
distinguished_name = dn
prompt = no
[ dn ]
[ ca_ext ]
basicConstraints = critical, CA:TRUE
keyUsage = critical, keyCertSign, cRLSign, digitalSignature
subjectKeyIdentifier = hash
authorityKeyIdentifier = keyid:always
[ leaf_ext ]
basicConstraints = critical, CA:FALSE
keyUsage = critical, digitalSignature, keyAgreement
subjectKeyIdentifier = hash
authorityKeyIdentifier = keyid, issuer
EOF

DAYS=365  # test material: a year, then make it again
new_key() { ossl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 -out "$1"; }
new_ca() {  # NAME SUBJECT
  new_key "$CA/$1.key"
  ossl req -config "$CA/openssl.cnf" -new -x509 -sha256 -days "$DAYS" -key "$CA/$1.key" -subj "$2" \
    -extensions ca_ext -set_serial "0x$(openssl rand -hex 8)" -out "$CA/$1.pem"
}
new_cert() {  # ROLE SUBJECT ISSUING_CA
  mkdir -p "$OUT/$1"
  new_key "$OUT/$1/key.pem"
  ossl req -config "$CA/openssl.cnf" -new -key "$OUT/$1/key.pem" -subj "$2" -out "$CA/$1.csr"
  ossl x509 -req -sha256 -days "$DAYS" -in "$CA/$1.csr" -CA "$CA/$3.pem" -CAkey "$CA/$3.key" \
    -set_serial "0x$(openssl rand -hex 8)" -extfile "$CA/openssl.cnf" -extensions leaf_ext -out "$OUT/$1/cert.pem"
  rm -f "$CA/$1.csr"
}
# The subject as Fast DDS compares it with a grant's subject_name (RFC 2253).
subject_of() { openssl x509 -in "$1" -noout -subject -nameopt RFC2253 | sed 's/^subject=//'; }

new_ca identity_ca "/O=bigha test/CN=bigha test identity CA"
new_ca permissions_ca "/O=bigha test/CN=bigha test permissions CA"
new_ca rogue_ca "/O=rogue/CN=unrelated identity CA"
new_cert daemon "/O=bigha test/CN=daemon" identity_ca
new_cert planner "/O=bigha test/CN=planner" identity_ca
new_cert planner2 "/O=bigha test/CN=planner2" identity_ca
new_cert mapper "/O=bigha test/CN=mapper" identity_ca
new_cert mapper2 "/O=bigha test/CN=mapper2" identity_ca
new_cert rogue "/O=bigha test/CN=rogue" rogue_ca

# Every topic of the wire protocol (idl/include/bigha/wire/topics.hpp): access control on reads and
# writes, metadata and data encrypted; discovery, liveliness and every RTPS message encrypted too.
# Only authenticated participants may join. Fast DDS parses these elements in exactly this order.
TOPICS=(plan_request plan_cancel map_update plan_solution plan_status daemon_status path_validity)
{
  cat <<'EOF'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>0</min><max>232</max></id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
EOF
  for t in "${TOPICS[@]}"; do
    cat <<EOF
        <topic_rule>
          <topic_expression>bigha/$t</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
EOF
  done
  cat <<'EOF'
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
} >"$CA/governance.xml"

# One grant per subject. Every bigha endpoint is in a pool's partition (bigha.pool.<pool>), and a
# client's requests, cancels and maps and the daemon's answers to it in the partition of its
# subject (bigha.pool.<pool>.id.<subject>, idl/include/bigha/wire/topics.hpp): the daemon learns who
# sent a sample from that partition, and only the subject's own grant lets a reader of its answers
# match, so these grants name each subject's own partition and no other. Fast DDS checks an
# endpoint's partitions against every criteria of the first allow_rule that lists its topic, so each
# (topics, partitions) pair is an allow_rule of its own.
NOT_BEFORE=$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)
NOT_AFTER=$(date -u -d "+$DAYS days" +%Y-%m-%dT%H:%M:%S)
rule() {  # publish|subscribe PARTITION TOPIC...
  local kind=$1 partition=$2 t
  shift 2
  echo "      <allow_rule>"
  echo "        <domains><id_range><min>0</min><max>232</max></id_range></domains>"
  echo "        <$kind>"
  echo "          <topics>"
  for t in "$@"; do echo "            <topic>bigha/$t</topic>"; done
  echo "          </topics>"
  echo "          <partitions><partition>$partition</partition></partitions>"
  echo "        </$kind>"
  echo "      </allow_rule>"
}
grant_open() {  # NAME SUBJECT
  echo "    <grant name=\"$1\">"
  echo "      <subject_name>$2</subject_name>"
  echo "      <validity><not_before>$NOT_BEFORE</not_before><not_after>$NOT_AFTER</not_after></validity>"
}
grant_close() {
  echo "      <default>DENY</default>"
  echo "    </grant>"
}
# The daemon: every partition of every pool (its readers subscribe bigha.pool.<pool>.id.*).
daemon_grant() {  # NAME SUBJECT
  grant_open "$1" "$2"
  rule publish 'bigha.pool.*' plan_solution plan_status daemon_status path_validity
  rule subscribe 'bigha.pool.*' plan_request plan_cancel map_update daemon_status
  grant_close
}
planner_grant() {  # NAME SUBJECT
  grant_open "$1" "$2"
  rule publish "bigha.pool.*.id.$2" plan_request plan_cancel
  rule subscribe "bigha.pool.*.id.$2" plan_solution plan_status path_validity
  rule subscribe 'bigha.pool.*' daemon_status
  grant_close
}
mapper_grant() {  # NAME SUBJECT
  grant_open "$1" "$2"
  rule publish "bigha.pool.*.id.$2" map_update
  rule subscribe 'bigha.pool.*' daemon_status
  grant_close
}
# The outsider grants itself everything, everywhere.
rogue_grant() {  # NAME SUBJECT
  grant_open "$1" "$2"
  rule publish '*' "${TOPICS[@]}"
  rule subscribe '*' "${TOPICS[@]}"
  grant_close
}
{
  cat <<'EOF'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
EOF
  daemon_grant daemon "$(subject_of "$OUT/daemon/cert.pem")"
  planner_grant planner "$(subject_of "$OUT/planner/cert.pem")"
  planner_grant planner2 "$(subject_of "$OUT/planner2/cert.pem")"
  mapper_grant mapper "$(subject_of "$OUT/mapper/cert.pem")"
  mapper_grant mapper2 "$(subject_of "$OUT/mapper2/cert.pem")"
  cat <<'EOF'
  </permissions>
</dds>
EOF
} >"$CA/permissions.xml"
# The outsider's own permissions: the same document shape, one grant for itself on every topic.
{
  sed -n '1,/<permissions>/p' "$CA/permissions.xml"
  rogue_grant rogue "$(subject_of "$OUT/rogue/cert.pem")"
  sed -n '/<\/permissions>/,$p' "$CA/permissions.xml"
} >"$CA/rogue_permissions.xml"

sign() {  # DOCUMENT.xml SIGNING_CA OUT.p7s
  ossl smime -sign -text -in "$CA/$1" -signer "$CA/$2.pem" -inkey "$CA/$2.key" -out "$3"
}
for role in daemon planner planner2 mapper mapper2; do
  cp "$CA/identity_ca.pem" "$OUT/$role/identity_ca.pem"
  cp "$CA/permissions_ca.pem" "$OUT/$role/permissions_ca.pem"
done
sign governance.xml permissions_ca "$OUT/daemon/governance.p7s"
sign permissions.xml permissions_ca "$OUT/daemon/permissions.p7s"
for role in planner planner2 mapper mapper2; do cp "$OUT/daemon/governance.p7s" "$OUT/daemon/permissions.p7s" "$OUT/$role/"; done
cp "$CA/rogue_ca.pem" "$OUT/rogue/identity_ca.pem"
cp "$CA/rogue_ca.pem" "$OUT/rogue/permissions_ca.pem"
sign governance.xml rogue_ca "$OUT/rogue/governance.p7s"
sign rogue_permissions.xml rogue_ca "$OUT/rogue/permissions.p7s"
echo "$SCRIPT_HASH" >"$CA/.made-by"
