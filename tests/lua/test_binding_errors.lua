-- test_binding_errors.lua: bad input raised after a binding has allocated its scratch
-- (node lists, damping lists, markers, array copies, core objects) leaks nothing, and the
-- messages name the function and the argument.
-- Two checks: ballast.memory().current (every counted core allocation) is back to its value
-- before the calls, and, in the ASan build of tools/test.sh (detect_leaks=1), LeakSanitizer
-- fails the test on any lost malloc.  Before the bindings used Lua-owned scratch,
-- `m:modal{ enrich = { nodes = {1, 2} }, damping = "bogus" }` leaked its node list there.
-- Also: the vector readers' one message style ("fn: field 'x' must ...") and the REPL-visible
-- classes.
local T = dofile(os.getenv("BALLAST_SOURCE") .. "/tests/lua/testlib.lua")
local ballast = require "ballast"
local c = ballast.contact

-- a small simply supported beam and its modes
local m = ballast.model()
m:material{ name = "steel", E = 210e9, nu = 0.3, rho = 7850 }
m:section{ name = "sq", rectangle = { 0.2, 0.2 } }
m:beam{ from = { 0, 0, 0 }, to = { 4, 0, 0 }, n = 8, section = "sq", material = "steel" }
m:fix{ nodes = m:select{ near = { 0, 0, 0 } }, dof = "ux,uy,uz,rx" }
m:fix{ nodes = m:select{ near = { 4, 0, 0 } }, dof = "uy,uz,rx" }
local modes = m:modal{ count = 4, check = false }
local rprof = c.profile{ points = { { -0.03, 0.002 }, { 0, 0 }, { 0.03, 0.002 } }, kind = "rail" }
local w, r = c.wheel_profile{}, c.rail_profile{}
collectgarbage()
local base = ballast.memory().current

-- Model:modal: enrich node scratch, then a bad damping (the leak of issue 12)
local err = T.raises(function() m:modal{ enrich = { nodes = { 1, 2 } }, damping = "bogus" } end,
  "Model:modal: field 'damping' is \"bogus\"; expected one of \"rayleigh\", \"full\"",
  "bad damping after enrich nodes")
T.check(not err:find("bad argument"), "no raw luaL_checkoption message: " .. err)
T.raises(function() m:modal{ enrich = { nodes = { 1, 99 } } } end, "node 99 %(entry 2%) out of range",
  "enrich node out of range")
T.raises(function() m:modal{ enrich = { nodes = { 1, 2 }, dofs = { "uz", "uq" } } } end,
  "Model:modal: enrich.dofs entry is \"uq\"", "bad enrich DOF after nodes")
T.raises(function() m:modal{ count = 2, damping = { 0.01, "x" }, check = false } end,
  "Model:modal: field 'damping'%[2%] must be a finite number, got string", "bad damping list entry")
T.raises(function() m:modal{ count = 2, damping = { alpha = 0.5, bta = 1e-5 }, check = false } end,
  "Model:modal damping: unknown parameter 'bta' %(did you mean 'beta'%?%)", "Rayleigh damping typo")
T.raises(function() modes:restrict{ 1, 1000 } end, "out of range", "restrict: bad node")

-- enums through bl_lua_checkenum: the function and the argument are named
T.raises(function() modes:participation("w", m) end,
  "Modes:participation: the direction is \"w\"; expected one of \"x\", \"y\", \"z\"", "direction")
T.raises(function() m:count("hex20") end, "Model:count: the element type is \"hex20\"", "element type")
local res = m:solve_static()
T.raises(function() res:field("uq") end, "StaticResult:field: the component is \"uq\"", "component")
T.raises(function() m:stresses({ { 0, 0, 0 } }) end, "Model:stresses: displacement table has 1 entries",
  "stresses: short table")
local u = {}
for i = 1, 9 do u[i] = { 0, 0, 1e-3 * i } end
T.check(m:stresses(u).count ~= nil, "stresses of a per-node {ux, uy, uz} table")
u[4] = { 0, 0 }
T.raises(function() m:stresses(u) end, "Model:stresses: displacement%[4%] must have 3 entries, got 2",
  "stresses: short entry")
u[4] = 7
T.raises(function() m:stresses(u) end, "Model:stresses: displacement%[4%] must be a table of 3 numbers, got number",
  "stresses: entry not a table")
T.raises(function() res:max(3) end, "StaticResult:max: the component must be a string, got number",
  "component type")

-- Modes:participation: scratch allocated before the assembly, a core error after it
local m2 = ballast.model()
m2:material{ name = "steel", E = 210e9, nu = 0.3, rho = 7850 }
m2:section{ name = "sq", rectangle = { 0.2, 0.2 } }
m2:beam{ from = { 0, 0, 0 }, to = { 4, 0, 0 }, n = 4, section = "sq", material = "steel" }
T.raises(function() modes:participation("z", m2) end, "Modes:participation: modes %(47 rows%) do not match",
  "participation with another model")
m2 = nil

-- vector readers: one style, "fn: field 'name' must ..."
T.raises(function() m:gravity{ 0, 0 } end, "Model:gravity: the acceleration must have 3 entries, got 2",
  "short vector")
T.raises(function() m:beam{ from = { 0, 0, "a" }, to = { 1, 0, 0 }, section = "sq", material = "steel" } end,
  "Model:beam: field 'from'%[3%] must be a finite number, got string", "non-number entry")
T.raises(function() m:beam{ points = { { 0, 0, 0 }, { 1, 0 } }, section = "sq", material = "steel" } end,
  "Model:beam: field 'points'%[2%] must have 3 entries, got 2", "matrix row")
T.raises(function() m:select{ box = { { 0, 0, 0 } } } end, "Model:select: field 'box' must have 2 rows, got 1",
  "box rows")
T.raises(function() m:section{ name = "r", rectangle = { 0.1, 0 / 0 } } end,
  "Model:section: field 'rectangle'%[2%] must be a finite number, got .*nan", "NaN refused")
local sys = ballast.system{}
T.raises(function() sys:rigid{ mass = 1, inertia = { 1, 1, 1 }, position = "x" } end,
  "System:rigid: field 'position' must be a table of 3 numbers, got string", "mbs vector")
T.raises(function() sys:flexible{ omega = { 10, 20 }, damping = { 0.1 } } end,
  "System:flexible: field 'damping' must have 2 entries, got 1", "mbs number list")
T.raises(function() sys:flexible{ omega = { 10 }, nodes = { { 0, 0 } }, shapes = { { 1 }, { 0 }, { 0 } } } end,
  "System:flexible: field 'nodes'%[1%] must have 3 entries, got 2", "mbs matrix row")

-- ballast.write_vtu: per-node fields in scratch, a bad entry after the first ones
local nn = 9
local uf = {}
for i = 1, nn do uf[i] = { 0, 0, i } end
uf[5] = { 0, 0 }
local vtu = T.tmp("binding_errors.vtu")
T.raises(function() ballast.write_vtu(m, vtu, { fields = { u = uf } }) end,
  "ballast.write_vtu: field 'u'%[5%] must have 3 entries, got 2", "vtu field entry")
uf[5] = { 0, 0, 0 / 0 }
T.raises(function() ballast.write_vtu(m, vtu, { fields = { u = uf } }) end,
  "field 'u'%[5%]%[3%] must be a finite number", "vtu field NaN")
local pf = {}
for i = 1, nn do pf[i] = i end
pf[2] = "x"
T.raises(function() ballast.write_vtu(m, vtu, { fields = { phi = pf } }) end,
  "field 'phi'%[2%] must be a number %(as entry 1%), got string", "vtu scalar entry")

-- System:run: probe markers in scratch, then a bad probe
local b = sys:rigid{ mass = 1, inertia = { 1, 1, 1 } }
T.raises(function() sys:run{ t_end = 0.01, progress = false, probes = { { body = b }, { body = 7 } } } end,
  "no body 7", "bad second probe")
T.raises(function() sys:run{ t_end = 0.01, progress = false, probes = { { body = b, at = { 0, 0 } } } } end,
  "System:run: field 'at' must have 3 entries, got 2", "probe point")
local h = sys:run{ t_end = 0.01, every = 0.005, progress = false, probes = { { body = b } } }
T.eq(#h.t, 3, "history rows at 0, 0.005, 0.01")
T.eq(#h.bodies[b].x, 3, "body column")
T.eq(#h.probes[1].ux, 3, "probe column")
T.check(sys:history() == h, "System:history() is the table run returned")

-- contact: arrays copied before the core objects exist
T.raises(function() c.profile{ points = { { 0, 0 }, 5 } } end,
  "ballast.contact.profile: points%[2%] must be a table of 2 numbers, got number", "profile point")
T.raises(function() c.rail{ profile = rprof, x = { 0, "a", 2 } } end,
  "ballast.contact.rail: field 'x'%[2%] must be a finite number", "rail x entry")
T.raises(function() c.rail{ profile = rprof, x = { 0 } } end, "field 'x' must have at least 2 entries",
  "rail x too short")
T.raises(function() c.geometry{ wheel = w, rail = r, y = { 0, "a" } } end,
  "ballast.contact.geometry: field 'y'%[2%] must be a finite number", "geometry y entry")
T.raises(function() c.geometry{ wheel = w, rail = r, y = { 0, 0.05 } } end, "derailment",
  "core error on the second row")
T.raises(function() c.conicity{ wheel = w, rail = r, amplitude = { 0.003, false } } end,
  "field 'amplitude'%[2%] must be a finite number, got boolean", "conicity amplitude")
T.raises(function() c.creep{ method = "fastsimm", a = 0.006, b = 0.004, N = 1e5 } end,
  "ballast.contact.creep: field 'method' is \"fastsimm\"; expected one of \"linear\", \"johnson_vermeulen\", \"shen_hedrick_elkins\", \"fastsim\"",
  "creep method names from core")
local xs = {}
for i = 0, 10 do xs[#xs + 1] = 0.5 * i end
local rail = c.rail{ profile = rprof, x = xs, side = "left", Y0 = 0.75 }
T.raises(function() rail:set_state{ q = { 1, 2, 3 } } end, "Rail:set_state: field 'q' must have 66 entries, got 3",
  "rail state length")
T.raises(function() rail:nope() end, "ballast.Rail has no field or method 'nope'", "Rail unknown key")
T.eq(type(getmetatable(rail).__methods.set_state), "function", "Rail methods in mt.__methods (REPL)")

-- nothing counted is left behind by the failed calls (the scratch is Lua's, freed by the GC)
rail, h, res, sys = nil, nil, nil, nil
collectgarbage()
collectgarbage()
T.eq(ballast.memory().current, base, "counted allocations back to the start")

T.done()
