#!/usr/bin/env bash
# Makes a throwaway certificate authority and certificates for TLS tests in DIR:
#   ca.pem                    test CA (key ca.key)
#   server.pem, server.key    server certificate for localhost / 127.0.0.1 / ::1, signed by ca
#   client.pem, client.key    client certificate (CN=motionq-test-client), signed by ca
#   other-ca.pem              an unrelated CA
#   other-client.pem/.key     a client certificate signed by other-ca (must be refused)
# EC P-256 keys, valid for 2 days. Never use these outside tests.
#
# Usage: scripts/make-test-certs.sh DIR
set -euo pipefail
dir="${1:?usage: make-test-certs.sh DIR}"
mkdir -p "$dir"
cd "$dir"

new_key() { openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$1" 2>/dev/null; }

make_ca() {  # name
  new_key "$1.key"
  openssl req -x509 -new -key "$1.key" -subj "/CN=motionq test $1" -days 2 -sha256 \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign" \
    -out "$1.pem" 2>/dev/null
}

make_leaf() {  # name ca subject extensions
  new_key "$1.key"
  openssl req -new -key "$1.key" -subj "$3" -out "$1.csr" 2>/dev/null
  printf '%s\n' "$4" >"$1.ext"
  openssl x509 -req -in "$1.csr" -CA "$2.pem" -CAkey "$2.key" -CAcreateserial -days 2 -sha256 \
    -extfile "$1.ext" -out "$1.pem" 2>/dev/null
  rm -f "$1.csr" "$1.ext"
}

make_ca ca
make_ca other-ca
make_leaf server ca "/CN=localhost" \
  "subjectAltName=DNS:localhost,IP:127.0.0.1,IP:::1
extendedKeyUsage=serverAuth"
make_leaf client ca "/CN=motionq-test-client" "extendedKeyUsage=clientAuth"
make_leaf other-client other-ca "/CN=motionq-rogue-client" "extendedKeyUsage=clientAuth"
chmod 600 ./*.key
