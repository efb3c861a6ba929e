#!/usr/bin/env bash
# Set up everything the project needs on a fresh Debian 12 machine, idempotently:
#   1. apt packages (only if missing; skipped, with one sentence, without apt or root)
#   2. .venv with the pinned Python packages, hash-checked (only if the lock/pyproject changed)
#   3. Pyomo's PyNumero library, so SolverFactory("cyipopt") works (where step 1 ran).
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
    hint="from your system's packages or python.org"
    command -v apt-get >/dev/null && hint="as root: apt-get install python3"
    echo "bootstrap: Python 3.11 or newer is required (found: ${PY:-none}); install it ($hint)." >&2
    exit 1
fi

# --- System packages (Debian only) ---------------------------------------------------------
# libamplsolver-dev (AMPL Solver Library) + cmake/g++/make are what the PyNumero build needs
# (pyomo_ipopt); Debian's own python3 can only create venvs with python3-venv installed.
# Without apt-get/dpkg-query (not Debian) or without root, they are skipped with one sentence:
# the venv still gets every Python package, and casadi_ipopt and scipy_slsqp run; pyomo_ipopt
# needs PyNumero's library, built below only where its Debian packages are present.
apt_pkgs=(libamplsolver-dev cmake g++ make)
[[ $("$PY" -c 'import sys; print(sys.base_prefix)') == /usr ]] && apt_pkgs+=(python3-venv)
PYNUMERO=1
if ! command -v dpkg-query >/dev/null || ! command -v apt-get >/dev/null; then
    echo "bootstrap: no apt-get/dpkg-query here (not Debian), so the system packages and Pyomo's PyNumero library are skipped: casadi_ipopt and scipy_slsqp will run, pyomo_ipopt will not (docs: Getting started, 'Other systems')."
    PYNUMERO=0
    skipped+=(apt pynumero)
else
    missing=()
    for p in "${apt_pkgs[@]}"; do
        dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
    done
    if ((${#missing[@]})) && ((EUID != 0)); then
        echo "bootstrap: not root, so the Debian packages ${missing[*]} are skipped (as root: apt-get install ${missing[*]}); casadi_ipopt and scipy_slsqp will run, pyomo_ipopt needs them."
        [[ " ${missing[*]} " == *" python3-venv "* ]] && { echo "bootstrap: Debian's python3 cannot make a venv without python3-venv; install it as root first." >&2; exit 1; }
        PYNUMERO=0
        skipped+=(apt pynumero)
    elif ((${#missing[@]})); then
        echo "bootstrap: installing Debian packages: ${missing[*]}"
        apt_log=$(mktemp)
        { apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}"; } \
            >"$apt_log" 2>&1 || { tail -n 20 "$apt_log" >&2; echo "bootstrap: apt-get failed; log in $apt_log." >&2; exit 1; }
        rm -f "$apt_log"
        done_+=("apt: ${missing[*]}")
    else
        skipped+=(apt)
    fi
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
stamp_new=$( { cat requirements-bootstrap.lock requirements.lock pyproject.toml; "$VENV/bin/python" -V; ls -d methods*/ 2>/dev/null || true; } | sha256sum | cut -d' ' -f1)
# uv installs a lock in seconds where pip takes over a minute (parallel downloads and unpacking);
# it comes from its own hash-checked lock, and compiles the bytecode up front as pip does, so no
# first import of a run pays for it
uv_install() { "$VENV/bin/uv" pip install --python "$VENV/bin/python" --compile-bytecode "$@"; }
NET_ERRORS='NewConnectionError|Failed to establish a new connection|Name or service not known|Temporary failure in name resolution|Network is unreachable|ConnectTimeout|ProxyError|Could not fetch URL|Failed to fetch|error sending request|dns error|Could not connect'
if [[ $(cat "$VENV/.bootstrap-stamp" 2>/dev/null) != "$stamp_new" ]]; then
    log=$VENV/pip-install.log
    # The lock pins every package (the runtime dependencies and every extra) with its hashes,
    # checked by --require-hashes; the project itself then goes in editable, without
    # dependencies (all in the lock) and with the lock's setuptools as its build backend.
    if ! { "$VENV/bin/python" -m pip install -q --require-hashes -r requirements-bootstrap.lock &&
           uv_install --require-hashes -r requirements.lock &&
           uv_install --no-deps --no-build-isolation -e .; } >"$log" 2>&1; then
        if grep -qE "$NET_ERRORS" "$log"; then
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
        if ! uv_install --require-hashes -r requirements-peers.lock >"$log" 2>&1; then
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
if ((PYNUMERO)) && [[ ! -f $PYOMO_CONFIG_DIR/lib/libpynumero_ASL.so ]]; then
    asl_lib=$(dpkg -L libamplsolver-dev | grep '/libamplsolver\.a$' | head -n1)
    "$VENV/bin/python" -m pyomo.contrib.pynumero.build \
        -DASL_INCLUDE_DIR=/usr/include/ampl-netlib-solvers -DASL_LIBRARY="$asl_lib" \
        >"$VENV/pynumero-build.log" 2>&1 || { tail -n 20 "$VENV/pynumero-build.log" >&2; echo "bootstrap: PyNumero build failed; log in $VENV/pynumero-build.log." >&2; exit 1; }
    done_+=(pynumero)
elif ((PYNUMERO)); then
    skipped+=(pynumero)
fi

# --- Sanity check, with no environment help: the back ends this machine can run -----------
if ((PYNUMERO)); then
    if ! env -u PYOMO_CONFIG_DIR "$VENV/bin/python" -c \
        "from pyomo.environ import SolverFactory; import sys; sys.exit(not SolverFactory('cyipopt').available())"; then
        echo "bootstrap: SolverFactory('cyipopt') is not available in $VENV." >&2
        exit 1
    fi
fi
if ! "$VENV/bin/python" -c "import casadi, scipy.optimize; x = casadi.SX.sym('x'); casadi.nlpsol('s', 'ipopt', {'x': x, 'f': x**2}, {'print_time': 0, 'ipopt.print_level': 0})" >/dev/null; then
    echo "bootstrap: CasADi's IPOPT does not load in $VENV." >&2
    exit 1
fi

awk -v d="${done_[*]:-nothing}" -v s="${skipped[*]:-nothing}" -v t0="$T0" -v t1="$EPOCHREALTIME" \
    'BEGIN { printf "bootstrap: did [%s]; up to date, skipped [%s]; %.1f s\n", d, s, t1 - t0 }'
