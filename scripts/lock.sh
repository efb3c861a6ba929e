#!/usr/bin/env bash
# Regenerate the locks from the declared dependencies, with the hash of every distribution:
#   requirements.lock        pyproject.toml with every extra (`dev`), plus setuptools (to build
#                            the editable install without network in --no-build-isolation)
#   requirements-peers.lock  the optional peers of the work-precision study, on top of it
#   requirements-bootstrap.lock  uv itself (this UV_VERSION), the installer of the two above
# scripts/bootstrap.sh installs uv with `pip install --require-hashes`, then the locks with
# `uv pip install --require-hashes`. Existing pins are
# kept where they still satisfy pyproject.toml (-c), so results do not move by accident; to
# move a package, delete its line from the lock first. Review the `git diff` of the locks.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
UV_VERSION=0.13.8
tool=$(mktemp -d)
trap 'rm -rf "$tool"' EXIT
python3 -m venv "$tool/venv"
"$tool/venv/bin/pip" install -q "uv==$UV_VERSION"
uv=$tool/venv/bin/uv
pins() { grep -E '^[A-Za-z0-9]' "$1" | sed 's/ \\$//' ; }  # name==version (; markers) lines of a lock
pins requirements.lock >"$tool/main.pins" 2>/dev/null || true
pins requirements-peers.lock >"$tool/peers.pins" 2>/dev/null || true
common=(--generate-hashes --universal --python-version 3.11 --custom-compile-command "bash scripts/lock.sh" --no-annotate -q)
echo "setuptools>=68" | "$uv" pip compile pyproject.toml - --extra dev -c "$tool/main.pins" "${common[@]}" \
    -o requirements.lock
printf 'drake\ngekko\ndymos\n' | "$uv" pip compile - -c requirements.lock -c "$tool/peers.pins" "${common[@]}" \
    -o requirements-peers.lock
echo "uv==$UV_VERSION" | "$uv" pip compile - "${common[@]}" -o requirements-bootstrap.lock
echo "lock: wrote requirements.lock ($(grep -cE '^[A-Za-z0-9]' requirements.lock) packages) and" \
     "requirements-peers.lock ($(grep -cE '^[A-Za-z0-9]' requirements-peers.lock))"
