# Copyright Contributors to the gardner project.
# SPDX-License-Identifier: Apache-2.0

"""Read gardner-aa's table.csv: one dict per (setup, channel, mode).

    import aa_table
    rows = aa_table.read("out/aa/table.csv")
    rows["sky", "T", "box"]["rmse"]          # a float, or None if empty

The reference rows are under channel "all".  Numbers are floats, pixel
counts ints, empty cells None.
"""

import csv


def _value(text):
    if text == "":
        return None
    try:
        return int(text)
    except ValueError:
        try:
            return float(text)
        except ValueError:
            return text


def read(path):
    rows = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f, restval=""):
            key = (r["setup"], r["channel"], r["mode"])
            rows[key] = {k: _value(v) for k, v in r.items()}
    return rows
