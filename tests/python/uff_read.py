"""Reads a UFF file with pyuff and dumps its datasets 58 for tiresweep's tests.

usage: uff_read.py FILE OUTDIR

For the k-th dataset 58 of FILE (from 1) it writes OUTDIR/k_x.npy (the
abscissa, float64) and OUTDIR/k_data.npy (the ordinates, complex128) and
prints one line `k key value` per header field.
"""

import sys

import numpy as np
import pyuff

FIELDS = [
    "binary",
    "func_type",
    "rsp_node",
    "rsp_dir",
    "ref_node",
    "ref_dir",
    "ord_data_type",
    "num_pts",
    "abscissa_spacing",
    "abscissa_spec_data_type",
    "ordinate_spec_data_type",
    "orddenom_spec_data_type",
    "abscissa_axis_units_lab",
    "ordinate_axis_units_lab",
    "orddenom_axis_units_lab",
    "id1",
    "id2",
    "id3",
    "id4",
    "id5",
]


def main():
    path, out = sys.argv[1], sys.argv[2]
    uff = pyuff.UFF(path)
    k = 0
    for i, set_type in enumerate(uff.get_set_types()):
        if set_type != 58:
            continue
        k += 1
        s = uff.read_sets(i)
        for key in FIELDS:
            print(k, key, s[key])
        np.save(f"{out}/{k}_x.npy", np.asarray(s["x"], dtype=np.float64))
        np.save(f"{out}/{k}_data.npy", np.asarray(s["data"], dtype=np.complex128))


if __name__ == "__main__":
    main()
