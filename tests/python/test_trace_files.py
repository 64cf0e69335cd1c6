"""A study's trace files as a user opens them (issue 22): the default .npy is what np.load reads,
with the CSV's column names, and holds the CSV's numbers at full precision."""
import os
import subprocess

import numpy as np
import pytest

CLI = os.environ.get("HYDROARC_CLI")


@pytest.mark.skipif(not CLI, reason="HYDROARC_CLI (the hydroarc binary) not given")
def test_npy_traces_are_the_csv_traces_at_full_precision(tmp_path):
    for fmt in ("npy", "csv"):
        subprocess.run([CLI, "study", "--no-identify", "--threads", "2", "--traces", fmt, "--out",
                        str(tmp_path / fmt)], check=True, stdout=subprocess.DEVNULL)
    npy = np.load(tmp_path / "npy" / "trace_set1_arc.npy")
    csv = tmp_path / "csv" / "trace_set1_arc.csv"
    with open(csv) as f:
        header = f.readline().strip().split(",")
    assert list(npy.dtype.names) == header
    assert not os.path.exists(tmp_path / "npy" / "trace_set1_arc.csv")
    text = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert text.shape == (npy.shape[0], len(header))
    for j, name in enumerate(header):
        # the CSV prints each column at 6-9 significant digits (t at 0.1 ms), the .npy keeps every bit
        assert np.allclose(text[:, j], npy[name], rtol=6e-6, atol=1e-4 if name == "t_s" else 1e-12), name
    e = npy["e_rad"]
    assert np.array_equal(e, npy["q_meas_rad"] - npy["qd_rad"])  # the very doubles of the run
