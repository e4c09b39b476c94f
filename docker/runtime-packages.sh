#!/usr/bin/env bash
# Prints, one a line and sorted, the Debian packages that provide the shared libraries the given
# ELF binaries load (per ldd). The container's build stage runs it so that the runtime stage
# installs exactly the libraries the binaries need, with no hand-kept list to drift.
# Fails, naming the library, when a library belongs to no installed package or is not found.
set -euo pipefail

if [ $# -eq 0 ]; then
  echo "usage: $0 BINARY..." >&2
  exit 2
fi

# Debian 12 has merged /usr, but dpkg records each file under one spelling of its path only.
owner_of() {
  local path=$1 candidate
  for candidate in "$path" "$(readlink -f "$path")" "/usr$path" "${path#/usr}"; do
    if dpkg-query -S "$candidate" 2>/dev/null; then
      return 0
    fi
  done
  return 1
}

missing=$(ldd "$@" | awk '/=> not found/ {print $1}' | sort -u)
if [ -n "$missing" ]; then
  echo "runtime-packages: libraries not found: $missing" >&2
  exit 1
fi

for lib in $(ldd "$@" | awk '$2 == "=>" && $3 ~ /^\// {print $3}' | sort -u); do
  line=$(owner_of "$lib") || {
    echo "runtime-packages: no installed package owns $lib" >&2
    exit 1
  }
  echo "${line%%:*}"
done | sort -u
