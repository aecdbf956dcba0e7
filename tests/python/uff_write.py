"""Writes a UFF dataset 58 with pyuff from a known mobility, for tiresweep's tests.

usage: uff_write.py OUT --freq F.npy --mobility Y.npy [options]

F holds frequencies in Hz, Y the mobility in m/(N s) (time dependence
e^{+iwt}). Options:

  --binary              write 58b instead of ASCII 58
  --even                declare even abscissa spacing (else uneven)
  --as KIND             mobility (default), accelerance (i w Y) or receptance
                        (Y / (i w); refused at 0 Hz)
  --rsp NODE:DIR        response node and direction (default 1:3)
  --ref NODE:DIR        reference node and direction (default 1:3)
  --gain-db G           scale |Y| by 10^(G/20)
  --noise-db S          multiply |Y| by 10^(n/20), n ~ N(0, S) per bin
  --seed K              seed of numpy's default_rng for the noise (default 1)
  --coherence C.npy     also write a coherence dataset (function type 6)
  --units               write a dataset 164 (SI) before the data
"""

import argparse
import os

import numpy as np
import pyuff


def dof(text):
    node, direction = text.split(":")
    return int(node), int(direction)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("out")
    p.add_argument("--freq", required=True)
    p.add_argument("--mobility", required=True)
    p.add_argument("--binary", action="store_true")
    p.add_argument("--even", action="store_true")
    p.add_argument("--as", dest="kind", default="mobility",
                   choices=["mobility", "accelerance", "receptance"])
    p.add_argument("--rsp", type=dof, default=(1, 3))
    p.add_argument("--ref", type=dof, default=(1, 3))
    p.add_argument("--gain-db", type=float, default=0.0)
    p.add_argument("--noise-db", type=float, default=0.0)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--coherence")
    p.add_argument("--units", action="store_true")
    a = p.parse_args()

    f = np.load(a.freq)
    y = np.load(a.mobility).astype(np.complex128)
    noise = np.random.default_rng(a.seed).normal(0.0, a.noise_db, f.size)
    y = y * 10.0 ** ((a.gain_db + noise) / 20.0)
    iw = 2j * np.pi * f
    if a.kind == "accelerance":
        data, numerator = iw * y, 12
    elif a.kind == "receptance":
        if np.any(f == 0.0):
            raise SystemExit("receptance from mobility is undefined at 0 Hz")
        data, numerator = y / iw, 8
    else:
        data, numerator = y, 11

    sets = []
    if a.units:
        sets.append(pyuff.prepare_164(units_code=1, units_description="SI",
                                      temp_mode=1, length=1.0, force=1.0,
                                      temp=1.0, temp_offset=273.15))
    common = dict(
        binary=int(a.binary), rsp_node=a.rsp[0], rsp_dir=a.rsp[1],
        ref_node=a.ref[0], ref_dir=a.ref[1], x=f,
        abscissa_spacing=int(a.even), abscissa_spec_data_type=18,
        abscissa_axis_units_lab="Hz", orddenom_spec_data_type=13,
        orddenom_axis_units_lab="N", id1="pyuff", id2="tiresweep test",
        id3="NONE", id4="NONE", id5="NONE",
    )
    units = {8: "m", 11: "m/s", 12: "m/s^2"}[numerator]
    sets.append(pyuff.prepare_58(func_type=4, data=data,
                                 ordinate_spec_data_type=numerator,
                                 ordinate_axis_units_lab=units, **common))
    if a.coherence:
        c = np.load(a.coherence).astype(np.float64)
        sets.append(pyuff.prepare_58(func_type=6, data=c,
                                     ordinate_spec_data_type=0,
                                     ordinate_axis_units_lab="NONE",
                                     **{**common, "orddenom_spec_data_type": 0,
                                        "orddenom_axis_units_lab": "NONE"}))
    # pyuff 2.5.8's "overwrite" mode truncates the file again after the
    # header of a 58b dataset; start from no file and append.
    if os.path.exists(a.out):
        os.remove(a.out)
    pyuff.UFF(a.out).write_sets(sets, mode="add")


if __name__ == "__main__":
    main()
