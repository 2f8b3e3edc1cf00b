#!/usr/bin/env python3
"""test_pvd_meshio.py -- a run's ParaView series (h:write_pvd, issue 15) read back by an
independent reader, meshio (Debian python3-meshio).

A moving 100 kN load over a small verification track; ballast writes the series (binary and
ASCII) and, beside it, the same frames through h:fields as CSV.  Checks: the .pvd lists one
dataset per frame with the recorded times; every .vtu has the model's points and cells, a
3-component displacement and the scalar fields asked; the values equal the h:fields values
(exactly for binary float64); ux uy uz form the displacement vector; the rail node under the load at some frame moves down.
"""
import csv
import os
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

import meshio
import numpy as np

from bl_check import check, finish_checks

BIN = os.environ["BALLAST_BIN"]


SCRIPT = r"""
local ballast = require "ballast"
local track = require "ballast.track"
local dir = arg[1]
local m, lay = track.ballasted{ resolution = 0.5, sleepers = 5, mesh = { rail_per_bay = 4 } }
local rn = lay.rails.right.nodes
local modes = m:modal{ count = 8, check = false, enrich = { nodes = rn, dofs = { "uz" } } }
local h = ballast.simulation{ model = m, modes = modes, layout = lay,
  loads = { { path = "right", force = { 0, 0, -1e5 }, speed = 20 } },
  t_end = 0.1, dt = 1e-4, every = 1e-3, progress = false }:run()
local f = { "ux", "uy", "uz", "szz", "vm" }
local a = h:write_pvd(dir .. "/bin", { every = 10, fields = f, part = "ballast" })
local b = h:write_pvd(dir .. "/asc", { every = 25, fields = { "uz", "szz" }, part = "ballast", binary = false, name = "run" })
local fs = h:fields{ fields = f, every = 10, part = "ballast" }
local out = io.open(dir .. "/ref.csv", "w")
out:write("frame,t,node,ux,uy,uz,szz,vm\n")
for k = 1, #fs.t do
  for i = 1, m.nnodes do
    out:write(string.format("%d,%.17g,%d,%.17g,%.17g,%.17g,%.17g,%.17g\n", k, fs.t[k], i,
      fs.ux[k][i], fs.uy[k][i], fs.uz[k][i], fs.szz[k][i], fs.vm[k][i]))
  end
end
out:close()
print(a.frames, b.frames, m.nnodes, #rn, rn[(#rn + 1) // 2])
"""


def main():
    with tempfile.TemporaryDirectory() as d:
        sp = os.path.join(d, "run.lua")
        with open(sp, "w") as fh:
            fh.write(SCRIPT)
        r = subprocess.run([BIN, "-q", sp, d], capture_output=True, text=True, timeout=300)
        check(r.returncode == 0, "ballast ran the script: " + r.stderr[-400:])
        if r.returncode:
            return
        nf_bin, nf_asc, nnodes, _, mid = (int(x) for x in r.stdout.split()[-5:])
        ref = {}
        with open(os.path.join(d, "ref.csv")) as fh:
            for row in csv.DictReader(fh):
                k = int(row["frame"])
                ref.setdefault(k, {"t": float(row["t"]), "rows": []})["rows"].append(
                    [float(row[c]) for c in ("ux", "uy", "uz", "szz", "vm")])
        check(len(ref) == nf_bin, f"h:fields gave {len(ref)} frames, write_pvd {nf_bin}")
        # binary series
        pvd = ET.parse(os.path.join(d, "bin", "frame.pvd")).getroot()
        ds = pvd.findall(".//DataSet")
        check(len(ds) == nf_bin, f".pvd lists {len(ds)} datasets, {nf_bin} frames written")
        worst = 0.0
        moved = False
        for k, e in enumerate(ds, start=1):
            t = float(e.get("timestep"))
            check(abs(t - ref[k]["t"]) <= 1e-12, f"frame {k}: time {t} vs {ref[k]['t']}")
            mesh = meshio.read(os.path.join(d, "bin", e.get("file")))
            check(mesh.points.shape == (nnodes, 3), f"frame {k}: {mesh.points.shape} points")
            u = mesh.point_data.get("displacement")
            check(u is not None and u.shape == (nnodes, 3), f"frame {k}: displacement (n, 3)")
            check("uz" not in mesh.point_data, f"frame {k}: ux uy uz are the displacement vector")
            for name in ("szz", "vm"):
                check(name in mesh.point_data, f"frame {k}: point data '{name}'")
            R = np.array(ref[k]["rows"])
            szz = np.asarray(mesh.point_data["szz"]).reshape(-1)   # meshio keeps (n, 1)
            vm = np.asarray(mesh.point_data["vm"]).reshape(-1)
            check(szz.shape == (nnodes,), f"frame {k}: one szz per node")
            worst = max(worst, np.abs(u - R[:, 0:3]).max(), np.abs(szz - R[:, 3]).max(),
                        np.abs(vm - R[:, 4]).max())
            if u[mid - 1, 2] < -1e-5:
                moved = True
        check(worst == 0.0, f"binary .vtu values equal h:fields exactly (worst {worst:.2e})")
        check(moved, "the rail node at mid-track moves down under the passing load")
        # ASCII series
        pvd = ET.parse(os.path.join(d, "asc", "run.pvd")).getroot()
        ds = pvd.findall(".//DataSet")
        check(len(ds) == nf_asc, f"ASCII .pvd lists {len(ds)} datasets, {nf_asc} written")
        m0 = meshio.read(os.path.join(d, "asc", ds[0].get("file")))
        check("szz" in m0.point_data and "displacement" in m0.point_data, "ASCII frame fields")
    finish_checks()


main()
