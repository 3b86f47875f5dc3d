#!/usr/bin/env bash
# Makes a test PKI for bigha's DDS Security secure mode (`bighad --security DIR`, `bigha ... --security DIR`):
#
#   OUTDIR/<role>/{identity_ca.pem, permissions_ca.pem, governance.p7s, permissions.p7s, cert.pem, key.pem}
#
# for the roles
#   daemon   bighad: reads requests, cancels and maps; writes solutions, statuses and its daemon status
#   planner  a planning client: writes requests and cancels; reads solutions, statuses, daemon statuses
#   mapper   a map publisher: writes maps; reads daemon statuses (publish_map waits for the daemons there)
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
ROLES=(daemon planner mapper rogue)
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

DAYS=7300  # 20 years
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
new_cert mapper "/O=bigha test/CN=mapper" identity_ca
new_cert rogue "/O=bigha test/CN=rogue" rogue_ca

# Every topic of the wire protocol (idl/include/bigha/wire/topics.hpp): access control on reads and
# writes, metadata and data encrypted; discovery, liveliness and every RTPS message encrypted too.
# Only authenticated participants may join. Fast DDS parses these elements in exactly this order.
TOPICS=(plan_request plan_cancel map_update plan_solution plan_status daemon_status)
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

# One grant per subject. Every bigha endpoint is in a pool's partition (bigha.pool.<pool>), and Fast
# DDS checks an endpoint's partitions against the grant (a criteria without <partitions> allows only
# the default, empty partition), so each criteria allows the pattern bigha.pool.*.
criteria() {  # publish|subscribe TOPIC...
  local kind=$1 t
  shift
  echo "        <$kind>"
  echo "          <topics>"
  for t in "$@"; do echo "            <topic>bigha/$t</topic>"; done
  echo "          </topics>"
  echo "          <partitions><partition>bigha.pool.*</partition></partitions>"
  echo "        </$kind>"
}
grant() {  # NAME SUBJECT PUBLISH_TOPICS SUBSCRIBE_TOPICS (space-separated lists)
  cat <<EOF
    <grant name="$1">
      <subject_name>$2</subject_name>
      <validity><not_before>2020-01-01T00:00:00</not_before><not_after>2040-01-01T00:00:00</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
EOF
  # shellcheck disable=SC2086  # the topic lists are meant to split
  criteria publish $3
  # shellcheck disable=SC2086
  criteria subscribe $4
  cat <<EOF
      </allow_rule>
      <default>DENY</default>
    </grant>
EOF
}
{
  cat <<'EOF'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
EOF
  grant daemon "$(subject_of "$OUT/daemon/cert.pem")" \
    "plan_solution plan_status daemon_status" "plan_request plan_cancel map_update daemon_status"
  grant planner "$(subject_of "$OUT/planner/cert.pem")" \
    "plan_request plan_cancel" "plan_solution plan_status daemon_status"
  grant mapper "$(subject_of "$OUT/mapper/cert.pem")" "map_update" "daemon_status"
  cat <<'EOF'
  </permissions>
</dds>
EOF
} >"$CA/permissions.xml"
# The outsider's own permissions: the same document shape, one grant for itself on every topic.
{
  sed -n '1,/<permissions>/p' "$CA/permissions.xml"
  grant rogue "$(subject_of "$OUT/rogue/cert.pem")" "${TOPICS[*]}" "${TOPICS[*]}"
  sed -n '/<\/permissions>/,$p' "$CA/permissions.xml"
} >"$CA/rogue_permissions.xml"

sign() {  # DOCUMENT.xml SIGNING_CA OUT.p7s
  ossl smime -sign -text -in "$CA/$1" -signer "$CA/$2.pem" -inkey "$CA/$2.key" -out "$3"
}
for role in daemon planner mapper; do
  cp "$CA/identity_ca.pem" "$OUT/$role/identity_ca.pem"
  cp "$CA/permissions_ca.pem" "$OUT/$role/permissions_ca.pem"
done
sign governance.xml permissions_ca "$OUT/daemon/governance.p7s"
sign permissions.xml permissions_ca "$OUT/daemon/permissions.p7s"
for role in planner mapper; do cp "$OUT/daemon/governance.p7s" "$OUT/daemon/permissions.p7s" "$OUT/$role/"; done
cp "$CA/rogue_ca.pem" "$OUT/rogue/identity_ca.pem"
cp "$CA/rogue_ca.pem" "$OUT/rogue/permissions_ca.pem"
sign governance.xml rogue_ca "$OUT/rogue/governance.p7s"
sign rogue_permissions.xml rogue_ca "$OUT/rogue/permissions.p7s"
echo "$SCRIPT_HASH" >"$CA/.made-by"
