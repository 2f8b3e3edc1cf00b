-- test_incompatible.lua: C3D8I with its incompatible-mode DOF kept global (CalculiX's bubble
-- mass, model.h BL_INCOMPAT_GLOBAL; on request) vs condensed (the default for every file
-- type: tests/lua/test_import_checks.lua), from Lua.
--  * one unit cube, bottom face fixed: 12 node + 9 internal DOF; the bubble mass has rank 1
--    per direction (P_m = 1 - xi_m^2 is 2/3 at every 2x2x2 Gauss point), so 15 finite
--    eigenvalues; summed over all of them the effective mass per direction equals r^T M r
--    of the rigid translation r (zero on the internal DOF) = rho V / 3 by hand:
--    rho * int ((1 + zeta) / 2)^2 dV, the consistent-mass weight of the free top face;
--  * a distorted C3D8I cantilever: static displacements, reactions and stresses identical
--    for global and condensed internal DOF (static condensation is exact); mode shapes at a
--    node, restriction to a node set (no internal rows), .vtu export and save/load work with
--    the extra DOF; a modes file is refused by the condensed model (different rows);
--  * option errors.  (Frequencies against ccx *FREQUENCY: tests/c/test_modal_ccx.c.)
local T = dofile(os.getenv("BALLAST_SOURCE") .. "/tests/lua/testlib.lua")
local ballast = require "ballast"

local function write(path, text)
  local f = assert(io.open(path, "w"))
  f:write(text)
  f:close()
end

local MAT = "*MATERIAL, NAME=S\n*ELASTIC\n210e9, 0.3\n*DENSITY\n7850\n"

-- one cube --------------------------------------------------------------------------------
local cube = T.tmp("incompat_cube.inp")
write(cube, "*NODE\n1,0,0,0\n2,1,0,0\n3,1,1,0\n4,0,1,0\n5,0,0,1\n6,1,0,1\n7,1,1,1\n8,0,1,1\n" ..
  "*ELEMENT, TYPE=C3D8I, ELSET=B\n1, 1, 2, 3, 4, 5, 6, 7, 8\n*NSET, NSET=BOT\n1, 2, 3, 4\n" ..
  MAT .. "*SOLID SECTION, ELSET=B, MATERIAL=S\n*BOUNDARY\nBOT, 1, 3\n")
local m1 = ballast.import(cube, { incompatible = "global" })
T.raises(function() m1:modal { count = 21 } end, "only 15 finite eigenvalues", "singular M")
local md1 = m1:modal { count = 15 }
T.eq(md1.ndof, 21, "12 node + 9 internal DOF")
T.eq(md1.sturm_count, 15, "Sturm count with internal DOF")
T.check(md1.max_residual <= 1e-8, "residuals")
for _, d in ipairs { "x", "y", "z" } do
  local _, me = md1:participation(d, m1)
  local s = 0
  for j = 1, #me do s = s + me[j] end
  T.near(s, 7850 / 3, 1e-10, "sum of effective masses " .. d .. " = rho V / 3")
end
local c1 = ballast.import(cube, { incompatible = "condensed" }):modal { count = 12 }
T.eq(c1.ndof, 12, "condensed: node DOF only")

-- distorted cantilever --------------------------------------------------------------------
local NX, NY, NZ = 6, 2, 2
local function nid(i, j, k) return 1 + i + (NX + 1) * (j + (NY + 1) * k) end
local t = { "*NODE\n" }
for k = 0, NZ do for j = 0, NY do for i = 0, NX do
  local x, y, z = 1.2 * i / NX, 0.3 * j / NY, 0.3 * k / NZ
  if i > 0 and i < NX then y = y + 0.01 * math.sin(3 * i + k); z = z + 0.008 * math.cos(i + j) end
  t[#t + 1] = string.format("%d, %.12g, %.12g, %.12g\n", nid(i, j, k), x, y, z)
end end end
t[#t + 1] = "*ELEMENT, TYPE=C3D8I, ELSET=B\n"
local e = 1
for k = 0, NZ - 1 do for j = 0, NY - 1 do for i = 0, NX - 1 do
  t[#t + 1] = string.format("%d, %d, %d, %d, %d, %d, %d, %d, %d\n", e, nid(i, j, k),
    nid(i + 1, j, k), nid(i + 1, j + 1, k), nid(i, j + 1, k), nid(i, j, k + 1),
    nid(i + 1, j, k + 1), nid(i + 1, j + 1, k + 1), nid(i, j + 1, k + 1))
  e = e + 1
end end end
t[#t + 1] = "*NSET, NSET=ROOT\n"
for k = 0, NZ do for j = 0, NY do t[#t + 1] = nid(0, j, k) .. ",\n" end end
t[#t + 1] = "*NSET, NSET=TIP\n"
for k = 0, NZ do for j = 0, NY do t[#t + 1] = nid(NX, j, k) .. ",\n" end end
t[#t + 1] = MAT .. "*SOLID SECTION, ELSET=B, MATERIAL=S\n*BOUNDARY\nROOT, 1, 3\n" ..
  "*CLOAD\n" .. nid(NX, NY, NZ) .. ", 3, -1e6\n" .. nid(NX, 0, NZ) .. ", 2, 3e5\n"
local path = T.tmp("incompat_block.inp")
write(path, table.concat(t))
local nel = NX * NY * NZ
local mg = ballast.import(path, { incompatible = "global" })
local mc = ballast.import(path, { incompatible = "condensed" })
local rg, rc = mg:solve_static(), mc:solve_static()
T.eq(rg.neq - rc.neq, 9 * nel, "9 internal DOF per C3D8I")
T.eq(mg.ndof, rg.neq, "Model.ndof counts the internal DOF")
T.eq(mc.ndof, rc.neq, "Model.ndof condensed")
local umax, du, rmax, dr = 0, 0, 0, 0
for n = 1, mg.nnodes do
  local a, b = { rg:u(n) }, { rc:u(n) }
  local ra, rb = { rg:reaction(n) }, { rc:reaction(n) }
  for d = 1, 3 do
    umax, du = math.max(umax, math.abs(b[d])), math.max(du, math.abs(a[d] - b[d]))
    rmax, dr = math.max(rmax, math.abs(rb[d])), math.max(dr, math.abs(ra[d] - rb[d]))
  end
end
T.check(umax > 0 and du <= 1e-10 * umax, "static u: global == condensed " .. du / umax)
T.check(rmax > 0 and dr <= 1e-10 * rmax, "reactions: global == condensed " .. dr / rmax)
local sg, sc = mg:stresses(rg), mc:stresses(rc)
local smax, ds = 0, 0
for n = 1, mg.nnodes do
  smax, ds = math.max(smax, math.abs(sc.vm[n])), math.max(ds, math.abs(sg.vm[n] - sc.vm[n]))
end
T.check(smax > 0 and ds <= 1e-9 * smax, "stresses: global == condensed " .. ds / smax)

local md = mg:modal { count = 8 }
T.eq(md.ndof, rg.neq, "modes: all free DOF incl. internal")
T.check(md.max_residual <= 1e-8 and md.orth_error <= 1e-10, "residual / orthogonality")
local cm = mc:modal { count = 8 }
T.check(math.abs(md.frequencies[8] - cm.frequencies[8]) > 1e-3 * cm.frequencies[8],
  "bubble mass changes the higher frequencies")
local tip = {}
for k = 0, NZ do for j = 0, NY do tip[#tip + 1] = nid(NX, j, k) end end
local rs = md:restrict(tip)
T.eq(rs.ndof, 3 * #tip, "restriction: node rows only")
local ux, uy, uz = md:shape(1, tip[1])
local vx, vy, vz = rs:shape(1, tip[1])
T.eq(ux, vx, "shape ux after restrict")
T.eq(uz, vz, "shape uz after restrict")
T.check(math.abs(uz) > 0 and uy == vy, "shape at a node")
local vtu = T.tmp("incompat_modes.vtu")
md:write_vtu(vtu, mg)
local f = assert(io.open(vtu, "rb"))
T.check(f:read("a"):find("mode_1", 1, true) ~= nil, "vtu has mode fields")
f:close()
local mfile = T.tmp("incompat.modes")
md:save(mfile)
local back = ballast.load_modes(mfile, mg)
T.near(back.frequencies[8], md.frequencies[8], 1e-15, "save/load")
T.raises(function() ballast.load_modes(mfile, mc) end, "fingerprint", "condensed model refused")

-- options --------------------------------------------------------------------------------
T.raises(function() ballast.import(path, { incompatible = "bubble" }) end, "incompatible",
  "bad import option")
T.raises(function() ballast.model { incompatible = 1 } end, "incompatible", "bad model option")
T.check(ballast.model { incompatible = "global" } ~= nil, "model option accepted")
T.done()
