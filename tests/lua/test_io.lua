-- test_io.lua: ballast.import, Model:export, ballast.write_vtu, ballast.write_pvd from Lua.
--  * mixed.inp: counts and total mass against rho * V by hand (2500 + 1800 kg of the two
--    unit hexes, the PIPE rail pi (ro^2 - ri^2) * 3 m * 7850, the 150 kg point mass);
--  * a unit cube in uniaxial tension (symmetry planes fixed, P on x = 1) imported from
--    .inp and solved: ux = P L / (E A), uy = uz = -nu ux (a homogeneous stress state,
--    exact for C3D8 and C3D8I);
--  * .inp round trip through Model:export; .msh import with materials/sections options;
--  * write_vtu / write_pvd files and their errors; bad files report file:line.
local T = dofile(os.getenv("BALLAST_SOURCE") .. "/tests/lua/testlib.lua")
local ballast = require "ballast"
local data = os.getenv("BALLAST_SOURCE") .. "/tests/data/"

local function write(path, text)
  local f = assert(io.open(path, "w"))
  f:write(text)
  f:close()
end

-- mixed.inp -------------------------------------------------------------------------------
local m = ballast.import(data .. "mixed.inp")
T.eq(m.nnodes, 14, "nodes")
T.eq(m.nelements, 8, "elements")
T.eq(m:count("hex8"), 2, "hexes")
T.eq(m:count("beam"), 3, "beams")
T.eq(#m.parts, 6, "parts")
local pipe = math.pi * (0.05 ^ 2 - 0.04 ^ 2)
T.near(m.total_mass, 2500 + 1800 + pipe * 3 * 7850 + 150, 1e-12, "total mass rho V")
T.near(m:mass_of("Soil"), 1800, 1e-12, "part mass")
T.check(tostring(m):find("hex8 2"), "tostring")

-- uniaxial tension of a unit cube --------------------------------------------------------
local E, nu, P = 2.0e11, 0.3, 4.0e6
for _, typ in ipairs({ "C3D8", "C3D8I" }) do
  local path = T.tmp("cube_" .. typ .. ".inp")
  write(path, ([[
*NODE
1, 0, 0, 0
2, 1, 0, 0
3, 1, 1, 0
4, 0, 1, 0
5, 0, 0, 1
6, 1, 0, 1
7, 1, 1, 1
8, 0, 1, 1
*ELEMENT, TYPE=%s, ELSET=CUBE
1, 1, 2, 3, 4, 5, 6, 7, 8
*NSET, NSET=X0
1, 4, 5, 8
*NSET, NSET=Y0
1, 2, 5, 6
*NSET, NSET=Z0
1, 2, 3, 4
*NSET, NSET=X1
2, 3, 6, 7
*MATERIAL, NAME=STEEL
*ELASTIC
%.17g, %.17g
*SOLID SECTION, ELSET=CUBE, MATERIAL=STEEL
*BOUNDARY
X0, 1, 1
Y0, 2, 2
Z0, 3, 3
*CLOAD
X1, 1, %.17g
]]):format(typ, E, nu, P / 4))
  local cube = ballast.import(path)
  local r = cube:solve_static()
  local ux = P / E      -- L = A = 1
  for node = 1, 8 do
    local x, y, z = cube:node(node)
    local u = { r:u(node) }
    T.abs(u[1], ux * x, 1e-12 * ux, typ .. " ux node " .. node)
    T.abs(u[2], -nu * ux * y, 1e-12 * ux, typ .. " uy node " .. node)
    T.abs(u[3], -nu * ux * z, 1e-12 * ux, typ .. " uz node " .. node)
  end
end

-- .inp round trip through Model:export ---------------------------------------------------
local out = T.tmp("lua_roundtrip.inp")
m:export(out)
local m2 = ballast.import(out)
T.eq(tostring(m2), tostring(m), "round trip tostring")
T.near(m2.total_mass, m.total_mass, 1e-14, "round trip mass")

-- .msh with materials and sections -------------------------------------------------------
local g = ballast.import(data .. "two_parts.msh", {
  materials = { Ballast = { E = 1.5e8, nu = 0.3, rho = 1800 },
                Subgrade = { E = 8e7, nu = 0.35, rho = 2000 },
                Rail = { E = 2.1e11, nu = 0.3, rho = 7850 } },
  sections = { Rail = { A = 7.7e-3, Iyy = 3e-5, Izz = 5e-6, J = 2e-6 } },
  hex = "incompatible" })
T.eq(g.nelements, 4, "msh elements")
T.near(g:mass_of("Ballast"), 1800, 1e-12, "msh hex mass (node order)")
T.near(g:mass_of("Rail"), 7.7e-3 * 2 * 7850, 1e-12, "msh rail mass")
T.raises(function() ballast.import(data .. "two_parts.msh") end,
  "two_parts.msh:55: physical group 'Ballast'", "msh without materials")
T.raises(function() ballast.import(data .. "mixed.inp", { hex = "full" }) end,
  "'hex' is only for .msh files", "inp with msh options")
T.raises(function() ballast.import(data .. "two_parts.msh", { material = {} }) end,
  "unknown parameter 'material'", "typo in options")
T.raises(function()
  ballast.import(data .. "two_parts.msh", { materials = { Ballast = { E = -1, nu = 0.3, rho = 1 } } })
end, "materials%['Ballast'%]", "bad material in options")

-- bad files -----------------------------------------------------------------------------
local bad = T.tmp("lua_bad.inp")
write(bad, "*NODE\n1, 0, 0, 0\n2, 0, oops, 0\n")
T.raises(function() ballast.import(bad) end, "lua_bad.inp:3: %*NODE: expected a coordinate",
  "malformed .inp")
T.raises(function() ballast.import(T.tmp("none.inp")) end, "cannot open", "missing file")
T.raises(function() ballast.import(T.tmp("x.obj")) end, "expected .inp or .msh", "extension")

-- write_vtu / write_pvd -----------------------------------------------------------------
local phi, u, c = {}, {}, {}
for i = 1, m.nnodes do
  local x, y, z = m:node(i)
  phi[i] = x + 2 * y + 3 * z
  u[i] = { x, y, z }
end
for i = 1, m.nelements do c[i] = i end
local vtu = T.tmp("lua_fields.vtu")
ballast.write_vtu(m, vtu, { fields = { phi = phi, u = u }, cell_fields = { idx = c } })
local f = assert(io.open(vtu, "rb"))
local text = f:read("a")
f:close()
T.check(text:find('Name="phi" NumberOfComponents="1"', 1, true), "vtu has phi")
T.check(text:find('Name="u" NumberOfComponents="3"', 1, true), "vtu has u")
T.check(text:find('Name="idx"', 1, true), "vtu has cell field")
T.check(text:find('<AppendedData encoding="raw">', 1, true), "binary by default")
T.raises(function() ballast.write_vtu(m, vtu, { fields = { phi = { 1, 2, 3 } } }) end,
  "field 'phi' has 3 entries, expected 14", "wrong length")
T.raises(function() ballast.write_vtu(m, vtu, { fields = { part = phi } }) end,
  "reserved", "reserved name")
T.raises(function() ballast.write_vtu(m, vtu, { feilds = {} }) end,
  "unknown parameter 'feilds'", "typo")
local pvd = T.tmp("lua_series.pvd")
ballast.write_pvd(pvd, { { file = "lua_fields.vtu", time = 0 }, { file = "b.vtu", time = 0.1 } })
f = assert(io.open(pvd))
text = f:read("a")
f:close()
T.check(text:find('timestep="0.10000000000000001"', 1, true), "pvd time")
T.raises(function() ballast.write_pvd(pvd, { { file = "a", time = 1 }, { file = "b", time = 0 } }) end,
  "times must not decrease", "pvd order")
T.done()
