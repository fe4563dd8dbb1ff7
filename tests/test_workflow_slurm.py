"""The tiny study through a real single-node SLURM (opt-in: root, apt and CLAYSED_SLURM_TEST=1).

Installs slurmctld, slurmd, slurm-client and munge from the Debian packages, writes a
single-node slurm.conf, and starts munged, slurmctld and slurmd inside a new network
namespace whose only interface is the loopback (so the daemons are reachable on 127.0.0.1
and nowhere else).  The tiny study then runs there with
``--workflow-profile workflow/profiles/slurm`` (executor slurm, no account, squeue status)
from a virtual environment that has claysed's ``slurm`` extra.  The daemons are stopped by
the PIDs they wrote, and the namespace goes with them.

The environment lives in ``$CLAYSED_SLURM_VENV`` (default ``~/.cache/claysed/venv-slurm``)
and is reused between runs.
"""

from __future__ import annotations

import os
import shutil
import socket
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from test_workflow import ROOT, RUN, copy_workflow

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(os.environ.get("CLAYSED_SLURM_TEST") != "1",
                       reason="set CLAYSED_SLURM_TEST=1 to install and run a local SLURM"),
    pytest.mark.skipif(not hasattr(os, "geteuid") or os.geteuid() != 0,
                       reason="installing and running SLURM daemons needs root"),
    pytest.mark.skipif(shutil.which("apt-get") is None, reason="needs apt-get (Debian packages)"),
    pytest.mark.skipif(shutil.which("unshare") is None, reason="needs unshare (util-linux)"),
]

PACKAGES = ["slurmctld", "slurmd", "slurm-client", "munge"]


def run(cmd, **kw):
    proc = subprocess.run(cmd, capture_output=True, text=True, **kw)
    assert proc.returncode == 0, f"{cmd} failed:\n{proc.stdout[-4000:]}\n{proc.stderr[-4000:]}"
    return proc.stdout


def slurm_venv() -> Path:
    """A venv with claysed (pinned) and its slurm extra; created once, then reused.  Its
    claysed is an editable install of *this* checkout: a venv made by another checkout
    (another clone on the same machine) is pointed here again before use."""
    venv = Path(os.environ.get("CLAYSED_SLURM_VENV", Path.home() / ".cache/claysed/venv-slurm"))
    install = [str(venv / "bin/python"), "-m", "pip", "install", "--quiet", "-c",
               str(ROOT / "requirements/constraints.txt"), "-e", f"{ROOT}[slurm]"]
    if not (venv / "bin/snakemake").exists() or not list(
            venv.glob("lib/python*/site-packages/snakemake_executor_plugin_slurm")):
        run([sys.executable, "-m", "venv", str(venv)])
        run(install, timeout=1800)
    where = subprocess.run([str(venv / "bin/python"), "-c", "import claysed; print(claysed.__file__)"],
                           capture_output=True, text=True)
    if where.returncode != 0 or not Path(where.stdout.strip()).resolve().is_relative_to(ROOT.resolve()):
        run(install, timeout=1800)
    return venv


def slurm_conf(state: Path) -> str:
    host = socket.gethostname().split(".")[0]
    cpus = os.cpu_count() or 1
    mem_mb = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") // 2**20
    return textwrap.dedent(f"""\
        ClusterName=claysedtest
        SlurmctldHost={host}(127.0.0.1)
        SlurmUser=root
        SlurmdUser=root
        AuthType=auth/munge
        CredType=cred/munge
        AuthInfo=socket={state}/munge/munge.socket
        MpiDefault=none
        ProctrackType=proctrack/linuxproc
        TaskPlugin=task/none
        SwitchType=switch/none
        SchedulerType=sched/builtin
        SelectType=select/cons_tres
        SelectTypeParameters=CR_Core_Memory
        ReturnToService=2
        # no slurmdbd: no accounting, so job status comes from squeue; keep finished jobs
        # visible for 10 minutes
        AccountingStorageType=accounting_storage/none
        JobAcctGatherType=jobacct_gather/none
        JobCompType=jobcomp/none
        MinJobAge=600
        SlurmctldPort=6817
        SlurmdPort=6818
        SlurmctldPidFile={state}/slurmctld.pid
        SlurmdPidFile={state}/slurmd.pid
        StateSaveLocation={state}/ctld
        SlurmdSpoolDir={state}/d
        SlurmctldLogFile={state}/slurmctld.log
        SlurmdLogFile={state}/slurmd.log
        NodeName={host} NodeAddr=127.0.0.1 CPUs={cpus} RealMemory={max(mem_mb - 256, 1000)} State=UNKNOWN
        PartitionName=main Nodes={host} Default=YES MaxTime=INFINITE State=UP
        """)


def test_tiny_study_on_local_slurm(tmp_path):
    env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
    # "when it can": a machine that cannot install the packages skips, saying why; once
    # they are installed, any failure of the study through SLURM fails the test
    try:
        run(["apt-get", "update", "-qq"], env=env, timeout=900)
        run(["apt-get", "install", "-y", "-qq", "--no-install-recommends", *PACKAGES], env=env,
            timeout=1800)
        venv = slurm_venv()
    except (AssertionError, subprocess.TimeoutExpired) as error:
        pytest.skip(f"cannot install SLURM or the slurm extra here: {str(error)[-500:]}")

    state = tmp_path / "slurm"
    for d in ("ctld", "d", "munge"):
        (state / d).mkdir(parents=True)
    # The default location: the SLURM executor clears SLURM_* variables (SLURM_CONF too)
    # before srun inside a job, so srun must find the config there.  Any existing file is
    # put back afterwards.
    conf = Path("/etc/slurm/slurm.conf")
    conf.parent.mkdir(parents=True, exist_ok=True)
    saved = conf.read_bytes() if conf.exists() else None
    conf.write_text(slurm_conf(state))
    key = state / "munge/munge.key"
    key.write_bytes(os.urandom(1024))
    key.chmod(0o400)
    socket_path = state / "munge/munge.socket"

    cwd = copy_workflow(tmp_path / "wf")
    host = socket.gethostname().split(".")[0]
    # Everything that talks to the daemons runs inside one network namespace with only
    # the loopback up; the script starts the daemons, runs the study, then stops the
    # daemons by the PIDs they wrote (trap), whatever the study's outcome.
    script = textwrap.dedent(f"""\
        set -euo pipefail
        ip link set lo up
        # getaddrinfo(AI_ADDRCONFIG) ignores 127/8: give the loopback one more IPv4 address,
        # which leads nowhere (the namespace has no other interface)
        ip addr add 10.255.255.1/32 dev lo
        export SLURM_CONF={conf} MUNGE_SOCKET={socket_path}
        stop() {{
            for f in {state}/slurmd.pid {state}/slurmctld.pid {state}/munge/munged.pid; do
                [ -s "$f" ] || continue
                pid=$(cat "$f"); kill "$pid" 2>/dev/null || true
                for i in $(seq 100); do [ -e /proc/$pid ] || break; sleep 0.1; done
            done
        }}
        trap stop EXIT
        munged --force --key-file={key} --socket={socket_path} \\
            --pid-file={state}/munge/munged.pid --log-file={state}/munge/munged.log \\
            --seed-file={state}/munge/munged.seed
        slurmctld -f {conf}
        slurmd -f {conf} -N {host}
        for i in $(seq 60); do
            sinfo -h -o %T 2>/dev/null | grep -qE '^idle' && break
            sleep 1
        done
        sinfo
        export PATH={venv}/bin:$PATH
        # the profile's slurm-no-account / squeue status / partition "main" / local rules
        snakemake --workflow-profile workflow/profiles/slurm --configfile .test/config/config.yaml \\
            --jobs 2 --local-cores 2 --slurm-init-seconds-before-status-checks 2 \\
            --latency-wait 10
        squeue -h -t all -o '%i %j %T' || true
        """)
    (state / "run.sh").write_text(script)
    try:
        proc = subprocess.run(["unshare", "--net", "bash", str(state / "run.sh")], cwd=cwd,
                              capture_output=True, text=True, timeout=1800)
    finally:
        if saved is None:
            conf.unlink()
        else:
            conf.write_bytes(saved)
    logs = "\n".join(f"--- {p.name}\n{p.read_text()[-3000:]}" for p in
                     (state / "slurmctld.log", state / "slurmd.log") if p.exists())
    assert proc.returncode == 0, (proc.stdout[-6000:] + proc.stderr[-6000:] + logs)

    import xarray as xr

    for point in (("0.001", "0.05"), ("1", "0.05")):
        with xr.open_dataset(cwd / RUN.format(*point, 1) / "trajectory.nc") as ds:
            assert ds.sizes["particle"] == 40
    for name in ("figure5", "figure6", "figure7", "max_density"):
        assert (cwd / f"results/figures/{name}.png").stat().st_size > 0
    assert "slurm" in proc.stdout + proc.stderr  # the jobs went through the executor
    # the daemons are gone: nothing holds their PID files' PIDs
    for f in ("slurmd.pid", "slurmctld.pid", "munge/munged.pid"):
        pid_file = state / f
        if pid_file.exists() and pid_file.read_text().strip():
            assert not Path(f"/proc/{pid_file.read_text().strip()}").exists(), f
