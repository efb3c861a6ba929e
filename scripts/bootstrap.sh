#!/usr/bin/env bash
# Set up everything the project needs on a fresh Debian 12 machine, idempotently:
#   1. apt packages (only if missing)   2. .venv with the pinned Python packages (only if the
#   lock/pyproject changed)   3. Pyomo's PyNumero library, so SolverFactory("cyipopt") works.
# Safe to run from any directory and as often as you like; a no-op run takes a few seconds.
#   --peers: also the optional peers of the work-precision study (requirements-peers.lock:
#            Drake, GEKKO, dymos), about 23 s and 330 MB more.
set -euo pipefail
PEERS=0
for arg in "$@"; do
    case $arg in
        --peers) PEERS=1 ;;
        *) echo "bootstrap: unknown option '$arg' (allowed: --peers)" >&2; exit 2 ;;
    esac
done
cd "$(dirname "${BASH_SOURCE[0]}")/.."
REPO=$PWD
VENV=$REPO/.venv
T0=$EPOCHREALTIME
done_=() skipped=()

# --- Interpreter: python3.11 if present, else python3; Snakemake 9 needs >= 3.11 -------------
PY=$(command -v python3.11 || command -v python3 || true)
if [[ -z $PY ]] || ! "$PY" -c 'import sys; sys.exit(sys.version_info < (3, 11))'; then
    echo "bootstrap: Python 3.11 or newer is required (found: ${PY:-none}); install it, e.g. 'apt-get install python3'." >&2
    exit 1
fi

# --- System packages ---------------------------------------------------------------------
# libamplsolver-dev (AMPL Solver Library) + cmake/g++/make are what the PyNumero build needs.
# Debian's own python3 can only create venvs with python3-venv installed.
apt_pkgs=(libamplsolver-dev cmake g++ make)
[[ $("$PY" -c 'import sys; print(sys.base_prefix)') == /usr ]] && apt_pkgs+=(python3-venv)
missing=()
for p in "${apt_pkgs[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if ((${#missing[@]})); then
    if ((EUID != 0)); then
        echo "bootstrap: missing Debian packages, please run: sudo apt-get install ${missing[*]}" >&2
        exit 1
    fi
    echo "bootstrap: installing Debian packages: ${missing[*]}"
    apt_log=$(mktemp)
    { apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}"; } \
        >"$apt_log" 2>&1 || { tail -n 20 "$apt_log" >&2; echo "bootstrap: apt-get failed; log in $apt_log." >&2; exit 1; }
    rm -f "$apt_log"
    done_+=("apt: ${missing[*]}")
else
    skipped+=(apt)
fi

# --- Virtual environment -----------------------------------------------------------------
# Recreate it if it is absent or broken (e.g. its base interpreter was removed).
if ! "$VENV/bin/python" -c '' 2>/dev/null; then
    rm -rf "$VENV"
    "$PY" -m venv "$VENV"
    done_+=(venv)
else
    skipped+=(venv)
fi

# --- Python packages: reinstall only when the inputs of the install change ----------------
# The stamp covers the lock, pyproject and the set of top-level packages: setuptools' editable
# install maps only the top-level packages that existed when it ran (e.g. methods/).
stamp_new=$( { cat requirements.lock pyproject.toml; "$VENV/bin/python" -V; ls -d methods*/ 2>/dev/null || true; } | sha256sum | cut -d' ' -f1)
if [[ $(cat "$VENV/.bootstrap-stamp" 2>/dev/null) != "$stamp_new" ]]; then
    log=$VENV/pip-install.log
    # -r pins every package exactly; the project itself goes in editable, with the bench extra.
    if ! "$VENV/bin/python" -m pip install -r requirements.lock -e ".[bench]" >"$log" 2>&1; then
        if grep -qE 'NewConnectionError|Failed to establish a new connection|Name or service not known|Temporary failure in name resolution|Network is unreachable|ConnectTimeout|ProxyError|Could not fetch URL' "$log"; then
            echo "bootstrap: cannot reach the Python package index (pip failed to connect; see $log)." >&2
        else
            tail -n 20 "$log" >&2
            echo "bootstrap: pip install failed; full log in $log." >&2
        fi
        exit 1
    fi
    echo "$stamp_new" >"$VENV/.bootstrap-stamp"
    rm -f "$VENV/pyomo/lib/libpynumero_ASL.so"   # rebuild against the (possibly new) Pyomo
    done_+=(pip)
else
    skipped+=(pip)
fi

# --- Optional peers (--peers): their own lock, their own stamp -----------------------------
if ((PEERS)); then
    peers_new=$( { cat requirements.lock requirements-peers.lock; "$VENV/bin/python" -V; } | sha256sum | cut -d' ' -f1)
    if [[ $(cat "$VENV/.bootstrap-peers-stamp" 2>/dev/null) != "$peers_new" ]]; then
        log=$VENV/pip-install-peers.log
        if ! "$VENV/bin/python" -m pip install -r requirements.lock -r requirements-peers.lock >"$log" 2>&1; then
            tail -n 20 "$log" >&2
            echo "bootstrap: pip install of the peers failed; full log in $log." >&2
            exit 1
        fi
        echo "$peers_new" >"$VENV/.bootstrap-peers-stamp"
        done_+=(peers)
    else
        skipped+=(peers)
    fi
fi

# --- PYOMO_CONFIG_DIR inside the venv, for activated shells and for .venv/bin/python itself --
# Pyomo looks for libpynumero_ASL.so under $PYOMO_CONFIG_DIR/lib (default ~/.pyomo, which would
# not travel with the project). A .pth line starting with "import" runs at every interpreter start.
export PYOMO_CONFIG_DIR=$VENV/pyomo
site=$("$VENV/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')
echo "import os; os.environ.setdefault('PYOMO_CONFIG_DIR', '$PYOMO_CONFIG_DIR')" >"$site/cdpr_pyomo_config_dir.pth"
grep -q PYOMO_CONFIG_DIR "$VENV/bin/activate" ||
    echo "export PYOMO_CONFIG_DIR='$PYOMO_CONFIG_DIR'" >>"$VENV/bin/activate"

# --- PyNumero's ASL library (about 2 s), built against Debian's libamplsolver ---------------
if [[ ! -f $PYOMO_CONFIG_DIR/lib/libpynumero_ASL.so ]]; then
    asl_lib=$(dpkg -L libamplsolver-dev | grep '/libamplsolver\.a$' | head -n1)
    "$VENV/bin/python" -m pyomo.contrib.pynumero.build \
        -DASL_INCLUDE_DIR=/usr/include/ampl-netlib-solvers -DASL_LIBRARY="$asl_lib" \
        >"$VENV/pynumero-build.log" 2>&1 || { tail -n 20 "$VENV/pynumero-build.log" >&2; echo "bootstrap: PyNumero build failed; log in $VENV/pynumero-build.log." >&2; exit 1; }
    done_+=(pynumero)
else
    skipped+=(pynumero)
fi

# --- Sanity check: the IPOPT route the benchmark relies on, with no environment help ---------
if ! env -u PYOMO_CONFIG_DIR "$VENV/bin/python" -c \
    "from pyomo.environ import SolverFactory; import sys; sys.exit(not SolverFactory('cyipopt').available())"; then
    echo "bootstrap: SolverFactory('cyipopt') is not available in $VENV." >&2
    exit 1
fi

awk -v d="${done_[*]:-nothing}" -v s="${skipped[*]:-nothing}" -v t0="$T0" -v t1="$EPOCHREALTIME" \
    'BEGIN { printf "bootstrap: did [%s]; up to date, skipped [%s]; %.1f s\n", d, s, t1 - t0 }'
