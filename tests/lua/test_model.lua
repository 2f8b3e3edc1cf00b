-- test_model.lua: the ballast.Model binding against closed forms and its error messages.
--   * uniaxial column (rollers): sigma_zz = -F/A at every node, von Mises = F/A,
--     eps_xx = nu F/(E A), top settlement F H/(E A);
--   * Timoshenko cantilever built with model:beam: PL^3/(3EI) + PL/(kGA);
--   * masses: rho * V of a sloped block (hand volume), reactions = weight;
--   * stiff block on ground springs: uz = -P / (n k);
--   * selections and set algebra counts from the grid layout;
--   * every bad input raises an error naming the field.
local T = dofile(os.getenv("BALLAST_SOURCE") .. "/tests/lua/testlib.lua")
local ballast = require "ballast"

-- uniaxial column 1 x 2 x 3 m on rollers
do
  local E, nu, F = 30e6, 0.25, 6e4
  local m = ballast.model()
  T.eq(m:material{ name = "soil", E = E, nu = nu, rho = 1800 }, "soil", "material name")
  local all = m:block{ box = {{0, 0, 0}, {1, 2, 3}}, n = {2, 3, 4}, ratio = {1, 1, 2},
                       material = "soil", part = "column" }
  T.eq(#all, 3 * 4 * 5, "block nodes")
  T.eq(m.nnodes, 60, "nnodes")
  T.eq(m:count("hex8"), 24, "hex count")
  local bottom = m:select{ plane = { point = {0, 0, 0}, normal = {0, 0, 1} } }
  local x0 = m:select{ plane = { point = {0, 0, 0}, normal = {1, 0, 0} } }
  local y0 = m:select{ box = {{-1, -0.01, -1}, {5, 0.01, 5}} }
  T.eq(#bottom, 12, "bottom nodes"); T.eq(#x0, 20, "x=0 nodes"); T.eq(#y0, 15, "y=0 nodes")
  m:fix{ nodes = bottom, dof = "uz" }
  m:fix{ nodes = x0, dof = {"ux"} }
  m:fix{ nodes = y0, dof = "uy" }
  local top = m:select{ plane = { point = {0, 0, 3}, normal = {0, 0, 1} } }
  -- consistent nodal forces of a uniform pressure on a 2 x 3 bilinear face grid
  local corners = m:select{ among = top, where = function(x, y) return (x == 0 or x == 1) and (y == 0 or y == 2) end }
  T.eq(#corners, 4, "top corners")
  local a = 1 / 2 * 2 / 3 -- cell area
  for _, i in ipairs(top:list()) do
    local x, y = m:node(i)
    local wx = (x == 0 or x == 1) and 0.5 or 1
    local wy = (y == 0 or y == 2) and 0.5 or 1
    m:load{ nodes = i, force = {0, 0, -F / 2 * wx * wy * a} }
  end
  local r = m:solve_static{}
  local s = m:stresses(r)
  local p = F / 2
  for _, i in ipairs({1, 17, 60}) do
    T.near(s.szz[i], -p, 1e-9, "sigma_zz node " .. i)
    T.near(s.vm[i], p, 1e-9, "von Mises node " .. i)
    T.near(s.exx[i], nu * p / E, 1e-9, "eps_xx node " .. i)
    T.abs(s.sxx[i], 0, 1e-9 * p, "sigma_xx node " .. i)
  end
  local uz = r:max("uz")
  T.near(uz, -p * 3 / E, 1e-9, "top settlement")
  local fx, fy, fz = r:total_reaction()
  T.near(fz, F, 1e-9, "total vertical reaction")
  T.abs(fx, 0, 1e-9 * F, "total x reaction")
  T.check(tostring(m):find("Model: 60 nodes, ", 1, true) ~= nil, "tostring " .. tostring(m))
  T.check(tostring(m):find("hex8 24; parts: column; mass 1.08e+04 kg", 1, true) ~= nil,
          "tostring " .. tostring(m))
  -- export hooks (writers in core/io_*.c): .vtu with the result fields, .inp round trip
  local vtu, inp = T.tmp("model_column.vtu"), T.tmp("model_column.inp")
  m:export(vtu, { result = r })
  local f = assert(io.open(vtu)); local txt = f:read("a"); f:close()
  T.check(txt:find('Name="von_mises"', 1, true) ~= nil, "vtu has von_mises")
  T.check(txt:find('Name="displacement"', 1, true) ~= nil, "vtu has displacement")
  m:export(inp)
  local back = ballast.import(inp)
  T.eq(back.nnodes, m.nnodes, "inp round trip nodes")
  local rb = back:solve_static()
  T.near(rb:max("uz"), uz, 1e-9, "round trip static solution")
  T.raises(function() m:export(T.tmp("x.stl")) end, "unknown file type", "export extension")
end

-- cantilever beam, tip load: Timoshenko closed form
do
  local E, nu, L, P = 210e9, 0.3, 3.0, 2e4
  local G = E / (2 * (1 + nu))
  local m = ballast.model()
  m:material{ name = "steel", E = E, nu = nu, rho = 7850 }
  m:section{ name = "rect", rectangle = {0.1, 0.2}, k = 5 / 6 }
  local line = m:beam{ from = {0, 0, 0}, to = {L, 0, 0}, n = 6, section = "rect", material = "steel" }
  T.eq(#line, 7, "beam nodes")
  m:fix{ nodes = m:select{ near = {0, 0, 0} }, dof = "all" }
  local tip = m:select{ near = {L, 0, 0} }
  m:load{ nodes = tip, force = {0, 0, -P} }
  local r = m:solve_static()
  local A, I = 0.1 * 0.2, 0.1 * 0.2 ^ 3 / 12
  local w = P * L ^ 3 / (3 * E * I) + P * L / (5 / 6 * G * A)
  local _, _, uz = r:u(tip[1])
  T.near(uz, -w, 1e-9, "cantilever tip deflection")
  local _, _, rz, mx, my = r:reaction(1)
  T.near(rz, P, 1e-9, "support force")
  T.near(my, -P * L, 1e-9, "support moment")
  T.near(m:mass_of("default"), 7850 * A * L, 1e-12, "beam mass")
end

-- sloped block mass, gravity reactions, ground springs
do
  local m = ballast.model()
  m:material{ name = "b", E = 1e12, nu = 0.2, rho = 2000 }
  m:block{ corners = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0},
                      {0, 0, 1}, {2, 0, 3}, {2, 1, 3}, {0, 1, 1}}, n = {3, 2, 2}, part = "slab" }
  T.near(m.total_mass, 2000 * 4, 1e-12, "sloped block mass = rho * 4 m^3")
  local bottom = m:select{ plane = { point = {0, 0, 0}, normal = {0, 0, 1} } }
  local k = 1e5
  T.eq(m:spring{ a = bottom, ground = true, k = k, dir = "z", part = "pads" }, #bottom, "springs")
  m:fix{ nodes = m:select{}, dof = "ux,uy" }
  m:gravity{0, 0, -9.81}
  local gx, gy, gz = m:gravity()
  T.eq(gz, -9.81, "gravity read back")
  local r = m:solve_static{}
  local _, _, uz = r:u(bottom[1])
  T.near(uz, -2000 * 4 * 9.81 / (#bottom * k), 1e-4, "rigid block on springs")
  m:set("bottom", bottom)
  T.eq(#m:select{ set = "bottom" }, #bottom, "named set")
end

-- a rail on coincident (unmerged) nodes of a fixed block, joined by pads in x, y, z:
-- the pad forces balance the load, the rail settles by about P / (n k) (stiff rail)
do
  local m = ballast.model()
  m:material{ name = "soil", E = 1e12, nu = 0.3, rho = 1 }
  m:material{ name = "steel", E = 210e9, nu = 0.3, rho = 7850 }
  m:block{ box = {{0, -0.5, -1}, {4, 0.5, 0}}, n = {8, 2, 2}, material = "soil" }
  m:fix{ nodes = m:select{ plane = { point = {0, 0, -1}, normal = {0, 0, 1} } } }
  local before = m.nnodes
  m:section{ name = "stiff", A = 1, Iyy = 10, Izz = 10, J = 10 }
  local rail = m:beam{ from = {0, 0, 0}, to = {4, 0, 0}, n = 8, section = "stiff",
                       material = "steel", merge = false, part = "rail" }
  T.eq(m.nnodes, before + 9, "merge = false: 9 new rail nodes on the block's nodes")
  local copy = ballast.model()
  copy:material{ name = "s", E = 1e9, nu = 0.3, rho = 1 }
  copy:block{ box = {{0, 0, 0}, {1, 1, 1}}, n = 2, merge = false }
  copy:block{ box = {{1, 0, 0}, {2, 1, 1}}, n = 2, merge = false }
  T.eq(copy.nnodes, 54, "duplicates kept"); T.eq(copy:merge{ tol = 1e-9 }, 9, "merge")
  T.eq(copy.nnodes, 45, "merged")
  local top = m:select{ among = m:select{ part = "default" }, plane = { point = {0, 0, 0}, normal = {0, 0, 1} } }
  local k = 1e6
  for _, d in ipairs({"x", "y", "z"}) do
    T.eq(m:spring{ a = rail, b = top, k = k, dir = d, part = "pads" }, 9, "pads " .. d)
  end
  m:fix{ nodes = rail, dof = "rx" }
  local P = 9e3
  m:load{ nodes = rail, force = {0, 0, -P}, total = true }
  local r = m:solve_static{}
  local _, _, uz = r:u(rail[5])
  T.near(uz, -P / (9 * k), 1e-5, "rail on pads")
end

-- selections and set algebra on a 4 x 2 x 1 grid
do
  local m = ballast.model()
  m:material{ name = "a", E = 1e9, nu = 0.3, rho = 1 }
  m:block{ box = {{0, 0, 0}, {4, 2, 1}}, n = {4, 2, 1} }
  local left = m:select{ box = {{-1, -1, -1}, {1, 9, 9}} }
  local bot = m:select{ plane = { point = {0, 0, 0}, normal = {0, 0, 1} } }
  T.eq(#(left + bot), 21, "union"); T.eq(#(left * bot), 6, "intersection")
  T.eq(#(bot - left), 9, "difference")
  local pred = m:select{ where = function(x, y, z) return x + y + z > 6.5 end }
  T.eq(#pred, 1, "predicate")
  local els = m:select{ elements = true, box = {{0, 0, 0}, {1, 2, 1}} }
  T.eq(#els, 2, "elements by centroid")
  T.eq(els.kind, "elements", "kind")
  local n = m:select{ near = {3.9, 1.1, 0.2} }
  local x, y, z = m:node(n[1])
  T.eq(x, 4.0, "near x"); T.eq(y, 1.0, "near y"); T.eq(z, 0.0, "near z")
  T.raises(function() return left + els end, "a node and an element selection", "mixed algebra")
  T.eq(#els:nodes(), 2 * 3 * 2, "nodes of two elements")
  T.eq(#m:select{ elements = true, within = left }, 2, "elements within a node set")
  m:section{ name = "r", A = 1e-2, Iyy = 1e-5, Izz = 1e-5, J = 1e-5 }
  local line, path = m:beam{ points = {{4, 2, 1}, {4, 0, 1}, {0, 0, 1}}, n = 2, section = "r" }
  T.eq(#line, 5, "polyline nodes"); T.eq(#path, 5, "path order")
  local px, py = m:node(path[1]); T.eq(px, 4.0, "path starts at the first point")
  local qx = m:node(path[5]); T.eq(qx, 0.0, "path ends at the last point")
  T.eq(m.nnodes, 30, "no new nodes: the polyline lies on block nodes")
end

-- errors name the field
do
  local m = ballast.model()
  T.raises(function() m:material{ name = "s", E = 0, nu = 0.3, rho = 1 } end, "E = 0 must be > 0", "E = 0")
  T.raises(function() m:material{ name = "s", E = 1e6, nu = 0.5, rho = 1 } end, "nu = 0.5", "nu")
  T.raises(function() m:material{ name = "s", E = 1e6, nu = 0.3, rho = 1, bta = 1 } end,
           "unknown parameter 'bta' %(did you mean 'beta'%?%)", "unknown key")
  T.raises(function() m:material{ name = "s", E = "x", nu = 0.3, rho = 1 } end, "field 'E'", "E type")
  m:material{ name = "s", E = 1e6, nu = 0.3, rho = 1 }
  m:material{ name = "t", E = 2e6, nu = 0.3, rho = 1 }
  T.raises(function() m:block{ box = {{0, 0, 0}, {1, 1, 1}}, n = 1 } end,
           "field 'material' is required", "two materials, none named")
  T.raises(function() m:block{ box = {{0, 0, 0}, {1, 1, 1}}, n = 1, material = "zz" } end,
           "unknown material 'zz'", "unknown material")
  T.raises(function() m:block{ box = {{0, 0, 0}, {1, 1, 1}}, n = {2, 0, 1}, material = "s" } end,
           "n%[2%] = 0", "zero cells")
  T.raises(function() m:block{ box = {{0, 0, 0}, {1, 1, 1}}, n = 2, material = "s", hex = "c3d20" } end,
           "field 'hex'", "bad hex")
  T.raises(function() m:block{ corners = {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1},
                                          {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, n = 1, material = "s" } end,
           "inverted element: Jacobian determinant %-", "inverted hex")
  T.raises(function() m:beam{ from = {0, 0, 0}, to = {1, 0, 0}, material = "s" } end,
           "field 'section' is required", "missing section")
  m:section{ name = "r", A = 1e-2, Iyy = 1e-5, Izz = 1e-5, J = 1e-5 }
  T.raises(function() m:beam{ from = {0, 0, 0}, to = {0, 0, 0}, section = "r", material = "s" } end,
           "zero length", "zero-length beam")
  T.raises(function() m:section{ name = "q", A = -1, Iyy = 1, Izz = 1, J = 1 } end, "A = %-1", "bad A")
  T.raises(function() m:fix{ nodes = 999, dof = "ux" } end, "node index 999 out of range 1..0", "node out of range")
  m:block{ box = {{0, 0, 0}, {1, 1, 1}}, n = 1, material = "s" }
  T.raises(function() m:fix{ nodes = 1, dof = "uw" } end, "unknown DOF 'uw'", "bad dof")
  T.raises(function() m:fix{ nodes = "nope" } end, "no node set named 'nope'", "bad set")
  T.raises(function() m:load{ nodes = 1 } end, "give 'force'", "load without force")
  T.raises(function() m:select{ plane = { point = {0, 0, 0} } } end, "needs point", "plane without normal")
  T.raises(function() m:select{ boxx = {} } end, "unknown parameter 'boxx'", "select typo")
  T.raises(function() m:solve_static{ tol = 1 } end, "unknown parameter 'tol'", "solve typo")
  T.raises(function() m:solve_static() end, "6 rigid%-body modes; free DOFs near node %d+ at %(", "free solid")
  T.raises(function() m:spring{ a = 1, ground = true, k = 1, dir = "axial" } end, "axial spring needs two nodes", "axial to ground")
  T.raises(function() m:gravity{ g = 1 } end, "expected {gx, gy, gz}", "gravity key")
  T.raises(function() ballast.model{ merge_tol = -1 } end, "merge_tol", "merge_tol")
end

-- tostring(model) counts the DOFs the solver numbers: a beam on a hex block with
-- beam_solid = "fix" loses the shared nodes' rotations (dof.c), as solve_static reports
do
  local m = ballast.model{ beam_solid = "fix" }
  m:material{ name = "s", E = 1e9, nu = 0.3, rho = 1 }
  m:section{ name = "r", A = 1e-2, Iyy = 1e-5, Izz = 1e-5, J = 1e-5 }
  m:block{ box = {{0, 0, 0}, {1, 1, 1}}, n = 1, material = "s" }
  m:fix{ nodes = m:select{ plane = { point = {0, 0, 0}, normal = {0, 0, 1} } } }
  m:beam{ from = {0, 0, 1}, to = {1, 0, 1}, n = 1, section = "r", material = "s" }
  m:load{ nodes = m:select{ plane = { point = {0, 0, 1}, normal = {0, 0, 1} } }, force = {0, 0, -1} }
  local r = m:solve_static{}
  -- 4 top nodes x 3 translations; the 2 beam nodes' rotations are fixed by beam_solid
  T.eq(r.neq, 12, "solver equations")
  T.check(tostring(m):find("Model: 8 nodes, 12 DOF", 1, true), "tostring DOF = solver's: " .. tostring(m))
end

T.done()
