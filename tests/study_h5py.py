"""study_h5py.py DIR - study files mavuq saved (tests/lua/study_h5py_export.lua
wrote them into DIR) read by h5py, as another program reads them:

  - every string attribute is a fixed-length UTF-8 string (h5py gives its
    bytes: a variable-length one would sit in HDF5's global heap, which has
    no checksum), and every choice mavuq was asked for (expected.txt: the
    kind, the store, the design, the surrogate's method and its options'
    choices such as transform) reads as that str: an attribute decoded, an
    option's dataset with .asstr();
  - /outputs/state reads as the states' names, those of mc.csv (written by
    r:write_samples), and /outputs/values as the outputs of mc.csv's done
    samples (NaN for the others), to the digits the CSV prints;
  - every dataset of more than one value is chunked, shuffled, deflated
    and checksummed (level 6 in mc6.h5, as asked), and mc6.h5 holds the
    same values as mc.h5.

Run with /usr/bin/python3 (Debian's python3-h5py)."""
import csv
import math
import sys

import h5py
import numpy

folder = sys.argv[1]
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)


def text_attributes(f, name):
    """Every attribute of every group of f that holds text: fixed-length UTF-8."""
    def visit(path, obj):
        for key in obj.attrs:
            t = obj.attrs.get_id(key).get_type()
            if t.get_class() != h5py.h5t.STRING:
                continue
            check(not t.is_variable_str() and t.get_cset() == h5py.h5t.CSET_UTF8,
                  "%s: /%s: attribute %s is not fixed-length UTF-8" % (name, path, key))
            obj.attrs[key].decode("utf-8")
    visit("", f)
    f.visititems(visit)


def filters(f, name, level):
    """Every dataset of more than one value: shuffle, deflate at level, Fletcher-32."""
    def visit(path, obj):
        if not isinstance(obj, h5py.Dataset) or obj.size < 2:
            return
        check(obj.chunks is not None, "%s: /%s is not chunked" % (name, path))
        check(obj.fletcher32, "%s: /%s has no Fletcher-32 checksum" % (name, path))
        check(obj.compression == "gzip", "%s: /%s: compression %s" % (name, path, obj.compression))
        check(level is None or obj.compression_opts == level,
              "%s: /%s: deflate level %s, expected %s" % (name, path, obj.compression_opts, level))
        check(obj.shuffle or obj.dtype.itemsize == 1, "%s: /%s is not shuffled" % (name, path))
    f.visititems(visit)


files = {name: h5py.File("%s/%s.h5" % (folder, name), "r")
         for name in ("mc", "mc6", "omp", "kriging")}
for name, f in files.items():
    text_attributes(f, name)
    filters(f, name, 6 if name == "mc6" else None)
    check(f.attrs["format_minor"] == 3, "%s: format_minor %s" % (name, f.attrs["format_minor"]))

choices = 0
with open("%s/expected.txt" % folder) as lines:
    for line in lines:
        name, obj, key, want = line.split()
        f = files[name]
        if obj.endswith("/options"):
            got = f[obj][key].asstr()[()]
            check(len(got) == 1 and isinstance(got[0], str) and got[0] == want,
                  "%s: %s/%s: %r, expected %r" % (name, obj, key, got, want))
        else:
            got = f[obj].attrs[key].decode("utf-8")
            check(got == want,
                  "%s: %s: attribute %s: %r, expected %r" % (name, obj, key, got, want))
        choices += 1

mc = files["mc"]
with open("%s/mc.csv" % folder) as text:
    rows = list(csv.DictReader(text))
states = list(mc["/outputs/state"].asstr()[()])
check(states == [row["state"] for row in rows], "mc: /outputs/state %s against mc.csv" % states)
check("failed" in states and "done" in states, "mc: states %s" % set(states))
# the columns of /outputs/values: each series over its times, then the scalars;
# mc.csv names them series@time (in time order) and by the scalar's name
header = list(rows[0].keys())
series = list(mc["/outputs/series"].asstr()[()])
times = len(mc["/outputs/times"])
columns = []
for s in series:
    at = [c for c in header if c.startswith(s + "@")]
    check(len(at) == times, "mc.csv: %d columns of %s, the file %d times" % (len(at), s, times))
    columns += at
columns += list(mc["/outputs/scalars"].asstr()[()])
values = mc["/outputs/values"][()]
check(values.shape == (len(rows), len(columns)),
      "mc: /outputs/values of shape %s" % (values.shape,))
compared = 0
for i, row in enumerate(rows):
    for j, column in enumerate(columns):
        got = values[i, j]
        if row["state"] != "done":
            check(math.isnan(got),
                  "mc: sample %d (%s): %s = %r" % (i + 1, row["state"], column, got))
            continue
        want = float(row[column])
        check(abs(got - want) <= 1e-14 * max(1.0, abs(want)),
              "mc: sample %d: %s = %r, mc.csv says %r" % (i + 1, column, got, want))
        compared += 1
check(numpy.array_equal(values, files["mc6"]["/outputs/values"][()], equal_nan=True),
      "mc6: other values than mc")

if failures:
    print("\n".join(failures))
    sys.exit(1)
print("study_h5py: %d choices read as str, %d states and %d values as mavuq wrote them, "
      "every dataset shuffled, deflated and checksummed" % (choices, len(states), compared))
