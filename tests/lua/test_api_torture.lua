-- test_api_torture.lua: every public function of the `ballast` table and every method of every
-- class it can reach, called as a hostile user would (issue 18): no arguments, each argument
-- replaced by a wrong type (nil, booleans, numbers, strings, tables, a function, a userdata of
-- another class), NaN, +-inf, huge values (1e300, 2^53, 2^31, 2^32 + 1), negative and
-- non-integer numbers, each field of a parameter table replaced the same way or removed, an
-- unknown extra field, '.' instead of ':' and every method of an object after an explicit
-- getmetatable(o).__gc(o).  Every call is made under pcall.  Asserted:
--  * the process survives (no crash; the ASan + UBSan build of tools/test.sh runs it too);
--  * an error is a string naming the function (or method) and, when one field of a parameter
--    table is at fault, that field; never "bad argument #-1", "attempt to index a ...",
--    "invalid option '%g'" (Lua internals leaking out) nor raw binary bytes;
--  * a freed object says so ("attempt to use a freed ballast.X");
--  * counts are integers in range (2^32 + 1 is not 1, 1e12 steps are refused, not 0);
--  * state survives: after the storm the pristine objects give the same modal frequencies,
--    static result and contact answer as before, and the victims still work.
-- The number of calls is printed ("torture calls: N").
local T = dofile(os.getenv("BALLAST_SOURCE") .. "/tests/lua/testlib.lua")
local ballast = require "ballast"
local c = ballast.contact
local SRC = os.getenv("BALLAST_SOURCE")
local tmp = T.tmp

local ncalls, nfail_msgs = 0, 0
local TRACE2 = os.getenv("TORTURE_TRACE") == "2"
local MAXREPORT = 400

-- failures are grouped (function, field, kind): the first message of each group is printed
local groups, group_order = {}, {}
local function report(key, msg)
  nfail_msgs = nfail_msgs + 1
  local g = groups[key]
  if not g then
    g = { n = 0, msg = msg }
    groups[key] = g
    group_order[#group_order + 1] = key
  end
  g.n = g.n + 1
end
-- known and handed over (/work/coord/requests.md "tort -> lead": lua/l_modal.c is the lead's);
-- printed, not failed, until fixed -- then this list is emptied
local PENDING = {}
local function pending(key)
  for _, p in ipairs(PENDING) do if key:find(p) then return true end end
  return false
end
local function flush_reports()
  for _, key in ipairs(group_order) do
    local g = groups[key]
    local line = string.format("%s (%d call%s like it)", g.msg, g.n, g.n > 1 and "s" or "")
    if pending(key) then print("PENDING: " .. line) else T.check(false, line) end
  end
end

local OPTS0 = ballast.options()

-- ---- objects ------------------------------------------------------------------------------
local function beam_model(n)
  local m = ballast.model()
  m:material{ name = "steel", E = 210e9, nu = 0.3, rho = 7850, beta = 1e-5 }
  m:section{ name = "sq", rectangle = { 0.2, 0.2 } }
  m:beam{ from = { 0, 0, 0 }, to = { 4, 0, 0 }, n = n or 4, section = "sq", material = "steel" }
  m:fix{ nodes = m:select{ near = { 0, 0, 0 } }, dof = "ux,uy,uz,rx" }
  m:fix{ nodes = m:select{ near = { 4, 0, 0 } }, dof = "uy,uz,rx" }
  return m
end
local function block_model()
  local m = ballast.model()
  m:material{ name = "soil", E = 50e6, nu = 0.3, rho = 1800 }
  m:block{ box = { { 0, 0, 0 }, { 2, 1, 1 } }, n = { 2, 1, 1 }, material = "soil" }
  m:fix{ nodes = m:select{ plane = { point = { 0, 0, 0 }, normal = { 0, 0, 1 } } }, dof = "all" }
  m:load{ nodes = m:select{ plane = { point = { 0, 0, 1 }, normal = { 0, 0, 1 } } }, force = { 0, 0, -1e3 } }
  return m
end

-- pristine objects: used only as arguments, compared before and after the storm
local P = beam_model()
local Pmodes = P:modal{ count = 4, check = false }
local f_before = {}
for i = 1, 4 do f_before[i] = Pmodes.frequencies[i] end
local PB = block_model()
local Pres = PB:solve_static()
local uz_before = select(3, Pres:u(PB:select{ plane = { point = { 0, 0, 1 }, normal = { 0, 0, 1 } } }:list()[1]))
local dir = SRC .. "/data/profiles/"
local g40 = 1 / 40
local Pcone = c.profile{ points = { { -0.06, -0.06 * g40 }, { 0, 0 }, { 0.06, 0.06 * g40 } },
                         kind = "wheel", name = "cone" }
local Prprof = c.profile(dir .. "circ_r300.prr", { smooth = 1e-10 })
local xs = {}
for i = 0, 40 do xs[#xs + 1] = 0.25 * i end
local Prail = c.rail{ profile = Prprof, x = xs, side = "left", Y0 = 0.75, Z0 = 0 }
local Zc = 0.46 - 0.3 + (0.3 - 1e-4) * math.sqrt(1 + g40 * g40) - g40 * (0.75 - 0.751)
local function wheel_rail_args()
  return { rail = Prail, wheel = Pcone, r0 = 0.46, position = { 5.1, 0.751, Zc },
           velocity = { 20, 0, 0 }, omega = { 0, 20 / 0.46, 0 }, mu = 0.3 }
end
local N_before = c.wheel_rail(wheel_rail_args()).contacts[1].N

-- victims: the self of the methods below (mutated by the calls that succeed)
local V = beam_model()
local Vmid = V:select{ near = { 2, 0, 0 } }[1]
local VM = beam_model()   -- only Model:modal calls: its constraints stay
local VB = block_model()
local Vsel = VB:select{ plane = { point = { 0, 0, 1 }, normal = { 0, 0, 1 } } }
local Vres = VB:solve_static()
local Vmodes = V:modal{ count = 4, check = false }
local Vprof = c.profile{ points = { { -0.03, 0.002 }, { 0, 0 }, { 0.03, 0.002 } }, kind = "rail" }
local Vwprof, Vrprof = c.wheel_profile{}, c.rail_profile{}
local Vrail = c.rail{ profile = Vprof, x = { 0, 0.5, 1, 1.5, 2 }, side = "left", Y0 = 0.75 }
local Vsys = ballast.system{ integrator = "rk4", dt = 1e-3 }
local Vbody = Vsys:rigid{ mass = 1, inertia = { 1, 1, 1 } }
local Vflex = Vsys:flexible{ name = "track", frequencies = { 8 }, damping = 0.03, fixed = true,
                             nodes = { { 0, 0, 0 } }, shapes = { { 0 }, { 0 }, { 1 } } }
Vsys:run{ t_end = 0.002, progress = false }
local Vprog = ballast.progress{ label = "torture", total = 10 }
local S = beam_model(20)
local Smodes = S:modal{ count = 4, check = false }
local Spath = {}
for i = 0, 20 do Spath[#Spath + 1] = S:select{ near = { 4 * i / 20, 0, 0 } }[1] end
-- a small ballasted track (5 sleepers) for the wheelset runs
local TK, TKlay = require("ballast.track").ballasted{ resolution = 0.5, sleepers = 5, mesh = { rail_per_bay = 4 } }
local TKmodes = TK:modal{ count = 8, check = false }
local function ws_args()
  return { model = TK, modes = TKmodes, layout = TKlay, progress = false, t_end = 0.002, every = 1e-3,
           wheelsets = { { x0 = 1.0, speed = 10, axle_load = 1e5 } } }
end
local function sim_args()
  return { model = S, modes = Smodes, progress = false,
           loads = { { path = Spath, force = { 0, 0, -1e4 }, speed = 20 } },
           probes = { mid = { node = Spath[11] } }, t_end = 0.004, dt = 1e-3, every = 1e-3 }
end
local Vsim = ballast.simulation(sim_args())
Vsim:run()
-- the history methods read their simulation's current history: a second simulation, never
-- run by the storm, keeps it at 5 rows (Simulation:run(0.5) would make h:animate draw 250 frames)
local Vh = ballast.simulation(sim_args()):run()
local Vfield = Vh:field{ index = 2 }
local Vimg = ballast.read_png((function()
  local p = tmp("torture_img.png")
  ballast.render{ model = PB, size = { 16, 16 }, out = p }
  return p
end)())

-- ---- bad values ---------------------------------------------------------------------------
local NaN = 0 / 0
local BAD = {
  { "nil", nil }, { "true", true }, { "false", false }, { "0", 0 }, { "-1", -1 }, { "0.5", 0.5 },
  { "-2.5", -2.5 }, { "NaN", NaN }, { "inf", math.huge }, { "-inf", -math.huge },
  { "1e300", 1e300 }, { "-1e300", -1e300 }, { "2^53", 2.0 ^ 53 }, { "2^31", 2 ^ 31 },
  { "2^32+1", 2 ^ 32 + 1 }, { "-2^31", -2 ^ 31 }, { "maxinteger", math.maxinteger },
  { "mininteger", math.mininteger }, { "1e-320", 1e-320 }, { "''", "" }, { "'x'", "x" },
  { "'1'", "1" }, { "control bytes", "a\1b\27[31mc\255\0d" }, { "escape codes", "\27[2J\27[31mred\7" }, { "{}", {} }, { "{1,2,3}", { 1, 2, 3 } }, { "{x=1}", { x = 1 } },
  { "function", function() return 1 end }, { "erroring function", function() error("boom") end },
  { "Progress", Vprog }, { "Image", Vimg },
}
-- the few bad values used for the positions after the first (keeps the storm short)
local BAD_SHORT = {
  { "nil", nil }, { "true", true }, { "NaN", NaN }, { "inf", math.huge }, { "-1", -1 },
  { "0.5", 0.5 }, { "2^32+1", 2 ^ 32 + 1 }, { "'x'", "x" }, { "{}", {} },
  { "function", function() return 1 end }, { "Progress", Vprog },
}

local FORBIDDEN = {
  "bad argument #%-", "bad argument #0", "attempt to index", "attempt to call",
  "attempt to perform arithmetic", "attempt to compare", "attempt to concatenate",
  "invalid option", "to '%?'", "C stack overflow",
}

-- check one failed call's message; fn = full name, short = last component, field = the field
-- (or nil) at fault, what = the call for the report
local function check_error(err, fn, short, field, what, names, baseline)
  local gk = fn .. "|" .. (field or "")
  if type(err) ~= "string" then
    report(gk .. "|type", what .. ": error is a " .. type(err) .. ", not a string")
    return
  end
  local named = err:find(fn, 1, true) or err:find("'" .. short .. "'", 1, true)
  for _, n in ipairs(names or {}) do named = named or err:find(n, 1, true) end
  if not named then
    report(gk .. "|name", what .. ": error does not name " .. fn .. ": " .. err)
  end
  for _, pat in ipairs(FORBIDDEN) do
    if err:find(pat) then report(gk .. "|" .. pat, what .. ": error leaks '" .. pat .. "': " .. err) end
  end
  if err:find("[%z\1-\8\11\12\14-\31\127]") then report(gk .. "|raw", what .. ": raw control bytes in: " .. err:gsub("[%c]", "?")) end
  -- the field must be named, unless the good call itself fails the same way now (a victim
  -- whose state refuses it: a material that exists, a system already initialized)
  if field and not err:find("%f[%w_]" .. field:gsub("%p", "%%%0") .. "%f[^%w_]")
     and not (baseline and baseline() == err) then
    report(gk .. "|field", what .. ": error does not name the field '" .. field .. "': " .. err)
  end
end

-- a caller compiled with the real name, so Lua knows the function's name as a user's call
-- would ("o:beam(...)" -> method 'beam', "ballast.contact.hertz(...)" -> field 'hertz')
local callers = {}
local function caller(fn, dot)
  local key = fn .. (dot and "." or "")
  if callers[key] then return callers[key] end
  local cls, meth = fn:match("^(%w+):(%w[%w_]*)$")
  local src
  if cls then
    src = dot and ("local o = ...; return function(...) return o." .. meth .. "(...) end")
               or ("local o = ...; return function(...) return o:" .. meth .. "(...) end")
  else
    src = "local ballast = ...; return function(...) return " .. fn .. "(...) end"
  end
  -- a neutral chunk name: the position prefix "(torture):1:" must not name the function for it
  local f = assert(load(src, "=(torture)"))
  callers[key] = f
  return f
end

local function pack(...) return { n = select("#", ...), ... } end

-- call fn (full name) on self (or nil) with args (a packed table); returns ok, err
local function call(fn, self, args, dot)
  ncalls = ncalls + 1
  if TRACE2 then io.stderr:write("   call ", fn, "\n") end
  local mk = caller(fn, dot)
  local f = mk(self or ballast)
  return pcall(f, table.unpack(args, 1, args.n))
end

local function shortname(fn) return fn:match("[:%.]([%w_]+)$") or fn end

local function deepcopy(t)
  if type(t) ~= "table" or getmetatable(t) then return t end
  local r = {}
  for k, v in pairs(t) do r[k] = deepcopy(v) end
  return r
end

local function copyargs(a)
  local r = { n = a.n }
  for i = 1, a.n do r[i] = deepcopy(a[i]) end
  return r
end

local function is_params(t) return type(t) == "table" and getmetatable(t) == nil and next(t) ~= nil
  and type(next(t)) == "string" end

-- torture one entry {fn, self = obj, args = {...} (a good call), nofields = {...}}
local function torture(e)
  local fn, self = e[1], e.self
  local short = shortname(fn)
  local good = e.args and pack(table.unpack(e.args, 1, e.n or #e.args)) or { n = 0 }
  local function baseline()
    local ok, err = call(fn, self, copyargs(good))
    return not ok and err or nil
  end
  local fp_before = e.fingerprint and e.fingerprint()
  local function try(args, field, what, dot)
    if TRACE2 then io.stderr:write("  ", what, "\n") end
    local ok, err = call(fn, self, args, dot)
    if e.fingerprint then
      -- a call that raised leaves the object as it was (no half-built beam or block)
      local fp = e.fingerprint()
      if not ok and fp ~= fp_before then report(fn .. "|state", what .. " raised but changed the object: " .. tostring(err)) end
      fp_before = fp
    end
    local skipped = false
    for pat in ((e.skip and field and e.skip[field]) or ""):gmatch("[^|]+") do
      skipped = skipped or (not ok and tostring(err):find(pat) ~= nil)
    end
    if not ok and not skipped then
      check_error(err, fn, short, field, what, e.names, baseline)
    end
    return ok, err
  end
  -- no arguments; each bad value as the only argument
  try({ n = 0 }, nil, fn .. "()")
  for _, b in ipairs(BAD) do try({ n = 1, b[2] }, nil, fn .. "(" .. b[1] .. ")") end
  -- each position of the good call replaced by a bad value
  for i = 1, good.n do
    for _, b in ipairs(i == 1 and BAD or BAD_SHORT) do
      local a = copyargs(good)
      a[i] = b[2]
      try(a, nil, fn .. " arg " .. i .. " = " .. b[1])
    end
    -- each field of a parameter table replaced, removed, and an unknown one added
    if is_params(good[i]) and not e.nofields then
      local keys = {}
      for k in pairs(good[i]) do keys[#keys + 1] = k end
      table.sort(keys)
      for _, k in ipairs(keys) do
        for _, b in ipairs(e.short and BAD_SHORT or BAD) do
          do
            local a = copyargs(good)
            a[i][k] = b[2]
            -- a missing field may be optional (then success is fine) or required (named)
            try(a, k, fn .. "{" .. k .. " = " .. b[1] .. "}")
          end
        end
      end
      -- one level down: a parameter table in a field (enrich = {nodes =}) or the first of a
      -- list of them (loads = {{path =, speed =}}): each of its fields replaced the same way
      for _, k in ipairs(keys) do
        local v = good[i][k]
        local sub, path = nil, nil
        if is_params(v) then sub, path = v, { k }
        elseif type(v) == "table" and getmetatable(v) == nil and is_params(v[1]) then sub, path = v[1], { k, 1 } end
        if sub and not e.nofields and not (e.loose and e.loose[k]) then
          local skeys = {}
          for sk in pairs(sub) do skeys[#skeys + 1] = sk end
          table.sort(skeys)
          for _, sk in ipairs(skeys) do
            for _, b in ipairs(BAD_SHORT) do
              local a = copyargs(good)
              local t = a[i]
              for _, pk in ipairs(path) do t = t[pk] end
              t[sk] = b[2]
              try(a, sk, fn .. "{" .. table.concat(path, ".") .. "." .. sk .. " = " .. b[1] .. "}")
            end
          end
          local a = copyargs(good)
          local t = a[i]
          for _, pk in ipairs(path) do t = t[pk] end
          t.zz_unknown = 1
          local ok = try(a, "zz_unknown", fn .. "{" .. table.concat(path, ".") .. ".zz_unknown = 1}")
          if ok then report(fn .. "|unknown." .. k, fn .. ": unknown field " .. k .. ".zz_unknown accepted") end
        end
      end
      local a = copyargs(good)
      a[i].zz_unknown = 1
      local ok = try(a, "zz_unknown", fn .. "{zz_unknown = 1}")
      if ok then report(fn .. "|unknown", fn .. ": unknown field zz_unknown accepted") end
    end
  end
  -- '.' for ':' and another class as self
  if self then
    try(good, nil, fn .. " with '.'", true)
    local meth = fn:match(":([%w_]+)$")
    local mt = getmetatable(self)
    local mtab = type(mt) == "table" and (rawget(mt, "__methods") or rawget(mt, "__index"))
    local mf = type(mtab) == "table" and rawget(mtab, meth) or self[meth]
    local other = (getmetatable(self) == getmetatable(Vprog)) and Vimg or Vprog
    local a = pack(other, table.unpack(good, 1, good.n))
    local wrong = assert(load("local f = ...; return function(...) return f(...) end", "=(torture)"))(mf)
    ncalls = ncalls + 1
    local ok, err = pcall(wrong, table.unpack(a, 1, a.n))
    -- called through a local the name is the local's: accept Lua's "bad argument #1 to 'f'"
    if not ok then check_error(err, fn, "f", nil, fn .. " on a " .. tostring(other):match("^%a+"), e.names) end
  end
end

-- ---- the public functions -----------------------------------------------------------------
local function a(...) return pack(...) end
local ENTRIES = {
  -- ballast.*
  { "ballast.checkopts", args = { { a = 1 }, { "a", "b" }, "f" }, names = { "f: " } },
  { "ballast.options", args = { { quiet = true, progress = "line", verbose = false, memory = "4G" } },
    after = function()   -- the storm set these (memory = 1e-320 ...): back to the start
      ballast.options{ quiet = OPTS0.quiet, progress = OPTS0.progress, verbose = OPTS0.verbose,
                       memory = OPTS0.memory > 0 and OPTS0.memory or false }
    end },
  { "ballast.clock" },
  { "ballast.memory" },
  -- ballast.mpi (one rank here; the MPI tests run the collectives on two)
  { "ballast.mpi.rank" },
  { "ballast.mpi.size" },
  { "ballast.mpi.barrier" },
  { "ballast.mpi.allgather", args = { "text" } },
  { "ballast.stats" },
  { "ballast.progress", args = { { label = "x", total = 3, unit = "it" } } },
  { "ballast.model", args = { { merge_tol = 1e-8, beam_solid = "curl", beam_solid_scale = 1,
                                incompatible = "condensed" } } },
  { "ballast.system", args = { { gravity = { 0, 0, -9.81 }, integrator = "abm", dt = 1e-3, order = 4,
                                 projection = true, tolerance = 1e-10 } } },
  { "ballast.system", args = { { integrator = "rk4", dt = 1e-3 } } },
  { "ballast.import", args = { SRC .. "/tests/data/does_not_exist.inp" } },
  { "ballast.import", args = { SRC .. "/tests/data/mixed.inp", { incompatible = "global" } } },
  { "ballast.import", args = { SRC .. "/tests/data/two_parts.msh", {
      materials = { Ballast = { E = 1.5e8, nu = 0.3, rho = 1800 }, Subgrade = { E = 8e7, nu = 0.35, rho = 2000 },
                    Rail = { E = 2.1e11, nu = 0.3, rho = 7850 } },
      sections = { Rail = { A = 7.7e-3, Iyy = 3e-5, Izz = 5e-6, J = 2e-6 } }, hex = "incompatible" } } },
  { "ballast.load_modes", args = { tmp("torture_none.modes"), P } },
  { "ballast.load_modes", args = { (function() local f = tmp("torture_p.modes"); Pmodes:save(f); return f end)(), P } },
  { "ballast.write_vtu", args = { PB, tmp("torture2.vtu"), { binary = true,
      fields = { phi = (function() local t = {}; for i = 1, PB.nnodes do t[i] = i end; return t end)() },
      cell_fields = { c = { 1, 2 } } } },
    -- a field {x = 1} is named by its own name: "field 'x' must be a table of 12 numbers"
    skip = { fields = "field 'x'", cell_fields = "field 'x'" } },
  { "Model:export", self = VB, args = { tmp("torture_r.vtu"), { result = Vres, binary = false } } },
  { "ballast.write_vtu", args = { PB, tmp("torture.vtu") } },
  { "ballast.write_pvd", args = { tmp("torture.pvd"), { { file = "a.vtu", time = 0 } } } },
  { "ballast.render", args = { { model = PB, deform = Pres, scale = 10, field = "uz", colormap = "viridis",
      camera = "side", size = { 16, 16 }, symmetric = true, edges = false, out = tmp("torture_r2.png") } } },
  { "ballast.render", args = { { model = PB, size = { 16, 16 }, out = tmp("torture_r.png") } } },
  { "ballast.render_sequence", args = { { model = PB, size = { 16, 16 }, ffmpeg = false,
      frames = { { deform = Pres, scale = 1 } }, out = tmp("torture_seq.png") } } },
  { "ballast.plot", args = { { series = { { x = { 0, 1 }, y = { 0, 1 } } }, size = { 64, 64 },
      out = tmp("torture_plot.png") } } },
  { "ballast.read_png", args = { tmp("torture_img.png") } },
  { "ballast.third_octave", args = { { dt = 1e-3, v = { 0, 1, 0, -1, 0, 1, 0, -1 } } } },
  { "ballast.simulation", args = { sim_args() } },
  -- (a wheelset simulation takes 0.2 s to make: the short list of bad values, layout is the
  -- builder's table and not checked key by key)
  { "ballast.simulation", args = { ws_args() }, short = true, loose = { layout = true },
    -- without an axle load the static start does not converge: a core bug, requests.md
    -- and a huge one puts the wheel off the rails (a physical answer)
    skip = { axle_load = "off the rails", x0 = "outside the right rail" } },
  -- ballast.contact.*
  { "ballast.contact.kalker", args = { { g = 1, nu = 0.25 } } },
  { "ballast.contact.hertz", args = { { N = 1e5, E = 2.1e11, nu = 0.3, R1x = 0.46, R1y = 0.3 } },
    -- without a radius the surfaces are flat: the message names the curvature sum A or B
    skip = { R1x = "relative curvature A", R1y = "relative curvature B" } },
  { "ballast.contact.creep", args = { { method = "linear", a = 0.006, b = 0.004, N = 1e5 } } },
  { "ballast.contact.profile", args = { { points = { { -0.03, 0.002 }, { 0, 0 }, { 0.03, 0.002 } },
                                          kind = "rail" } } },
  { "ballast.contact.wheel_profile", args = { {} } },
  { "ballast.contact.rail_profile", args = { {} } },
  { "ballast.contact.geometry", args = { { wheel = Vwprof, rail = Vrprof, y = 0.003 } } },
  { "ballast.contact.conicity", args = { { wheel = Vwprof, rail = Vrprof, amplitude = 0.003 } },
    skip = { amplitude = "derailment" } },   -- a large amplitude derails: a physical answer
  { "ballast.contact.rail", args = { { profile = Prprof, x = { 0, 1, 2 }, side = "left", Y0 = 0.75,
                                       Z0 = 0 } } },
  { "ballast.contact.wheel_rail", args = { wheel_rail_args() },
    skip = { r0 = "exceeds max_force", position = "exceeds max_force" } },  -- deep penetration: named by its force
  -- Model
  { "Model:material", self = V, fingerprint = function() return V:fingerprint() end, args = { { name = "m2", E = 1e9, nu = 0.2, rho = 1000, alpha = 0,
                                           beta = 0 } } },
  { "Model:section", self = V, fingerprint = function() return V:fingerprint() end, args = { { name = "s2", A = 0.01, Iyy = 1e-5, Izz = 1e-5, J = 2e-5,
                                          k = 0.8 } } },
  { "Model:part", self = V, fingerprint = function() return V:fingerprint() end, args = { { name = "p2", hex = "full" } } },
  { "Model:block", self = V, fingerprint = function() return V:fingerprint() end, args = { { box = { { 10, 0, 0 }, { 11, 1, 1 } }, n = { 1, 1, 1 },
                                        material = "steel", ratio = { 1, 1, 1 } } } },
  { "Model:beam", self = V, fingerprint = function() return V:fingerprint() end, args = { { from = { 0, 5, 0 }, to = { 1, 5, 0 }, n = 1, section = "sq",
                                       material = "steel" } } },
  { "Model:block", self = V, args = { { corners = { { 20, 0, 0 }, { 21, 0, 0 }, { 21, 1, 0 }, { 20, 1, 0 },
      { 20, 0, 1 }, { 21, 0, 1 }, { 21, 1, 1 }, { 20, 1, 1 } }, n = 1, material = "steel", hex = "incompatible",
      merge = false } } },
  { "Model:spring", self = V, args = { { a = 1, b = 2, k = 1e6, c = 1, dir = "axial", part = "p2" } },
    skip = { a = "appears twice", b = "appears twice" } },  -- a list a = {1, 2, 3} pairs node 2 with itself
  { "Model:select", self = V, args = { { box = { { -1, -1, -1 }, { 1, 1, 1 } }, elements = false } } },
  { "Model:select", self = V, args = { { plane = { point = { 0, 0, 0 }, normal = { 1, 0, 0 }, tol = 1e-6 } } } },
  { "Model:select", self = V, args = { { where = function(x, y, z) return x < 1 end, set = "s" } } },
  { "Model:select", self = V, args = { { elements = true, part = "p2" } } },
  { "Model:spring", self = V, fingerprint = function() return V:fingerprint() end, args = { { a = 1, ground = true, k = 1e6, c = 10, dir = "z" } } },
  { "Model:mass", self = V, fingerprint = function() return V:fingerprint() end, args = { { at = 2, m = 1 } } },
  { "Model:select", self = V, fingerprint = function() return V:fingerprint() end, args = { { near = { 2, 0, 0 }, tol = 1e-6 } } },
  { "Model:set", self = V, fingerprint = function() return V:fingerprint() end, args = { "s", V:select{ near = { 0, 0, 0 } } } },
  { "Model:fix", self = V, fingerprint = function() return V:fingerprint() end, args = { { nodes = { 1 }, dof = "ux", value = 0 } } },
  { "Model:load", self = V, fingerprint = function() return V:fingerprint() end, args = { { nodes = { Vmid }, force = { 0, 0, -1 } } } },
  { "Model:gravity", self = V, fingerprint = function() return V:fingerprint() end, args = { { 0, 0, -9.81 } } },
  { "Model:solve_static", self = VB, fingerprint = function() return VB:fingerprint() end, args = { {} } },
  { "Model:stresses", self = VB, fingerprint = function() return VB:fingerprint() end, args = { Vres } },
  { "Model:merge", self = V, fingerprint = function() return V:fingerprint() end, args = { { tol = 1e-8 } } },
  { "Model:node", self = V, fingerprint = function() return V:fingerprint() end, args = { 1 } },
  { "Model:element", self = V, fingerprint = function() return V:fingerprint() end, args = { 1 } },
  { "Model:count", self = V, fingerprint = function() return V:fingerprint() end, args = { "beam" } },
  { "Model:mass_of", self = V, fingerprint = function() return V:fingerprint() end, args = {} },
  { "Model:fingerprint", self = V, args = {} },
  { "Model:export", self = V, fingerprint = function() return V:fingerprint() end, args = { tmp("torture.inp") } },
  { "Model:modal", self = V, fingerprint = function() return V:fingerprint() end, args = { { count = 2, check = false, tol = 1e-13, block = 2 } } },
  { "Model:modal", self = VM, fingerprint = function() return VM:fingerprint() end, args = { { range = { 0, 200 }, shift = -1, sturm = true, check = false,
      damping = { alpha = 0.1, beta = 1e-5 }, enrich = { nodes = { 2 }, dofs = { "uz" } } } },
    -- an empty enrich list is named by enrich; shift = -1e300 by the Sturm count it spoils
    skip = { nodes = "enrich selects no free DOF", dofs = "enrich selects no free DOF", shift = "Sturm check" } },
  { "Model:modal", self = VM, fingerprint = function() return VM:fingerprint() end, args = { { count = 2, damping = { 0.01, 0.02 }, check = false } } },
  -- Selection (C __index: s:list(), s:nodes())
  { "Selection:list", self = Vsel, args = {} },
  { "Selection:nodes", self = Vsel, args = {} },
  -- StaticResult
  { "StaticResult:u", self = Vres, args = { 1 } },
  { "StaticResult:reaction", self = Vres, args = { 1 } },
  { "StaticResult:field", self = Vres, args = { "uz" } },
  { "StaticResult:max", self = Vres, args = { "uz" } },
  { "StaticResult:total_reaction", self = Vres, args = {} },
  -- Modes
  { "Modes:save", self = Vmodes, args = { tmp("torture.modes") } },
  { "Modes:shape", self = Vmodes, args = { 1, 2 } },
  { "Modes:displacements", self = Vmodes, args = { { 1, 0, 0, 0 } } },
  { "Modes:restrict", self = Vmodes, args = { { 1, 2 } } },
  { "Modes:participation", self = Vmodes, args = { "z", V } },
  { "Modes:receptance", self = Vmodes, args = { { node = Vmid, dof = "uz", freqs = { 1, 10 } } } },
  { "Modes:receptance", self = Vmodes, args = { { node = Vmid, dof = "uz", freqs = { 1, 10 }, response = Vmid,
      response_dof = "uy", out = tmp("torture_rec.png"), title = "t" } } },
  { "Modes:truncate", self = Vmodes, args = { 3 } },
  { "Modes:set_damping", self = Vmodes, args = { 0.02 } },
  { "Modes:write_vtu", self = Vmodes, args = { tmp("torture_modes.vtu"), V } },
  -- Profile, Rail
  { "Profile:evaluate", self = Vprof, args = { 0.01 } },
  { "Profile:curvature", self = Vprof, args = { 0.01 } },
  { "Profile:points", self = Vprof, args = {} },
  { "Profile:export", self = Vprof, args = { tmp("torture.prr") } },
  { "Profile:plot", self = Vprof, args = { { out = tmp("torture_prof.png") } } },
  { "Rail:set_state", self = Vrail, args = { { q = (function() local q = {}; for i = 1, 30 do q[i] = 0 end; return q end)() } } },
  -- System
  { "System:rigid", self = Vsys, args = { { mass = 1, inertia = { 1, 1, 1 }, position = { 0, 0, 0 } } } },
  { "System:flexible", self = Vsys, args = { { frequencies = { 5 }, damping = 0.01, fixed = true,
                                               nodes = { { 0, 0, 0 } }, shapes = { { 0 }, { 0 }, { 1 } } } },
    -- three frequencies for one shape column: the message names 'shapes'; a moving frame
    -- without mass points: named by what it lacks
    skip = { frequencies = "'shapes'", fixed = "a moving frame needs mass points" } },
  { "System:wheelset", self = Vsys, args = { { speed = 10, axle_load = 1e4 } } },
  { "System:joint", self = Vsys, args = { { type = "revolute", i = "ground", j = Vbody, at = { 0, 0, 0 },
                                            axis = { 0, 1, 0 } } } },
  { "System:spring", self = Vsys, args = { { i = "ground", j = Vbody, k = 10 } } },
  { "System:bushing", self = Vsys, args = { { i = "ground", j = Vbody, K = { 1, 1, 1, 1, 1, 1 } } } },
  { "System:force", self = Vsys, args = { { body = Vbody, value = { 0, 0, 1 } } } },
  { "System:torque", self = Vsys, args = { { body = Vbody, value = { 0, 0, 1 } } } },
  { "System:modal_force", self = Vsys, args = { { body = Vflex, mode = 1, value = 1 } } },
  { "System:init", self = Vsys, args = {} },
  { "System:integrator", self = Vsys, args = { "rk4" } },
  { "System:step", self = Vsys, args = { 1 } },
  { "System:run", self = Vsys, args = { { t_end = 0.003, every = 0.001, progress = false } } },
  { "System:run", self = Vsys, args = { { duration = 0.002, every = 0.001, progress = false,
                                          probes = { { body = Vbody, at = { 0, 0, 0 } } } } } },
  { "System:history", self = Vsys, args = {} },
  { "System:state", self = Vsys, args = { Vbody } },
  { "System:set_state", self = Vsys, args = { Vbody, { velocity = { 0, 0, 0 } } } },
  { "System:energy", self = Vsys, args = {} },
  { "System:momentum", self = Vsys, args = {} },
  { "System:time", self = Vsys, args = {} },
  { "System:violation", self = Vsys, args = {} },
  { "System:lambda", self = Vsys, args = { 1 } },
  { "System:stiffening", self = Vsys, args = {} },
  { "System:stats", self = Vsys, args = {} },
  -- Simulation and its history
  { "Simulation:run", self = Vsim, args = {} },
  { "Simulation:step", self = Vsim, args = { 1 } },
  { "Simulation:state", self = Vsim, args = {} },
  { "Simulation:time", self = Vsim, args = {} },
  { "Simulation:history", self = Vsim, args = {} },
  { "history:field", self = Vh, args = { { index = 1 } } },
  { "history:fields", self = Vh, args = { { fields = { "uz" }, every = 2 } } },
  { "history:write_csv", self = Vh, args = { tmp("torture_h.csv") } },
  { "history:write_pvd", self = Vh, args = { tmp("torture_h.pvd"), { every = 4 } } },
  { "history:plot", self = Vh, args = { { y = "probes.mid.uz", out = tmp("torture_h.png") } } },
  { "history:animate", self = Vh, args = { { path = tmp("torture_anim.png"), every = 4, size = { 16, 16 } } },
    skip = { path = "out = '" } },  -- render_sequence refuses the extension, quoting the path
  -- Field, Progress
  { "Field:displacements", self = Vfield, args = {} },
  { "Field:field", self = Vfield, args = { "uz" } },
  { "Field:u", self = Vfield, args = { 1 } },
  { "Image:pixel", self = Vimg, args = { 1, 1 } },
  { "Progress:update", self = Vprog, args = { 1 } },
  { "Progress:done", self = Vprog, args = {} },
}
-- the distributed backend, in a build that has it (without: "built without MPI", below)
if ballast.mpi.available then
  ENTRIES[#ENTRIES + 1] = { "Model:modal", self = VM, fingerprint = function() return VM:fingerprint() end,
    args = { { count = 2, backend = "slepc", ncv = 12, tol = 1e-12 } }, short = true }
end

-- every public function is in ENTRIES (a new one without a torture entry fails here)
local listed = {}
for _, e in ipairs(ENTRIES) do listed[e[1]] = true end
local function scan(tbl, prefix, seen)
  for k, v in pairs(tbl) do
    if type(k) == "string" and not k:match("^_") then
      if type(v) == "function" then
        T.check(listed[prefix .. k], "no torture entry for " .. prefix .. k)
      elseif type(v) == "table" and not seen[v] and getmetatable(v) == nil then
        seen[v] = true
        scan(v, prefix .. k .. ".", seen)
      end
    end
  end
end
scan(ballast, "ballast.", { [ballast] = true })
for name, mt in pairs(debug.getregistry()) do
  if type(name) == "string" and name:match("^ballast%.%u") and type(mt) == "table" then
    local class = name:match("^ballast%.(.*)$")
    for _, field in ipairs{ "__index", "__methods" } do
      local methods = rawget(mt, field)
      if type(methods) == "table" then
        for k, v in pairs(methods) do
          if type(v) == "function" and not k:match("^_") then
            T.check(listed[class .. ":" .. k], "no torture entry for " .. class .. ":" .. k)
          end
        end
      end
    end
  end
end

local t0 = ballast.clock()
local only = os.getenv("TORTURE_ONLY")
for _, e in ipairs(ENTRIES) do
  if not only or e[1]:find(only, 1, true) then
    if os.getenv("TORTURE_TRACE") then io.stderr:write(e[1], "\n") end
    torture(e)
    if e.after then e.after() end
  end
end

-- ---- after an explicit __gc ---------------------------------------------------------------
-- every method of a freed object raises "attempt to use a freed ballast.X" (like a closed
-- Lua file); __tostring, __len and field reads do not crash; a second __gc is harmless.
-- Objects that depend on a freed one (a Selection, Modes, result or simulation of a freed
-- Model, a Rail of a freed Profile) raise too instead of reading freed memory.
local function free(o) local mt = getmetatable(o); mt.__gc(o) end
local function fresh_sim()
  local sm = beam_model(20)
  local smodes = sm:modal{ count = 4, check = false }
  local path = {}
  for i = 0, 20 do path[#path + 1] = sm:select{ near = { 4 * i / 20, 0, 0 } }[1] end
  local s = ballast.simulation{ model = sm, modes = smodes, progress = false,
    loads = { { path = path, force = { 0, 0, -1e4 }, speed = 20 } }, t_end = 0.002, dt = 1e-3 }
  return s, sm, smodes
end
local FACTORIES = {
  Model = function() return beam_model() end,
  Selection = function() return block_model():select{ plane = { point = { 0, 0, 1 }, normal = { 0, 0, 1 } } } end,
  StaticResult = function() return block_model():solve_static() end,
  Modes = function() return beam_model():modal{ count = 2, check = false } end,
  Profile = function() return c.profile{ points = { { -0.03, 0.002 }, { 0, 0 }, { 0.03, 0.002 } }, kind = "rail" } end,
  Rail = function() return c.rail{ profile = Vprof, x = { 0, 0.5, 1, 1.5, 2 }, side = "left", Y0 = 0.75 } end,
  System = function()
    local s = ballast.system{ integrator = "rk4", dt = 1e-3 }
    s:rigid{ mass = 1, inertia = { 1, 1, 1 } }
    s:flexible{ frequencies = { 8 }, fixed = true, nodes = { { 0, 0, 0 } }, shapes = { { 0 }, { 0 }, { 1 } } }
    s:run{ t_end = 0.002, progress = false }
    return s
  end,
  Simulation = function() return (fresh_sim()) end,
  Progress = function() return ballast.progress{ label = "freed", total = 2 } end,
  Image = function() return ballast.read_png(tmp("torture_img.png")) end,
}
local function freed_ok(err) return type(err) == "string" and err:find("freed", 1, true) end
for _, e in ipairs(ENTRIES) do
  local cls, meth = e[1]:match("^(%u%w*):([%w_]+)$")
  if cls and FACTORIES[cls] then
    local o = FACTORIES[cls]()
    free(o)
    free(o)   -- twice: harmless
    ncalls = ncalls + 2
    local ok, err = call(e[1], o, pack(table.unpack(e.args or {}, 1, e.n or #(e.args or {}))))
    if cls == "Progress" then
      -- a finished progress bar may be finished or updated again (no resource behind it)
      if not ok then check_error(err, e[1], meth, nil, e[1] .. " after __gc") end
    elseif ok then report(e[1] .. "|gc", e[1] .. " after __gc: no error")
    elseif not freed_ok(err) then report(e[1] .. "|gc", e[1] .. " after __gc: not 'freed': " .. tostring(err))
    else check_error(err, e[1], meth, nil, e[1] .. " after __gc") end
    ncalls = ncalls + 3
    pcall(tostring, o)
    pcall(function() return #o end)
    pcall(function() return o.nope, o.n, o.count end)
  end
end
-- every metamethod of every class called with the wrong object (Lua's io: __gc(5) raises)
for name, mt in pairs(debug.getregistry()) do
  if type(name) == "string" and name:match("^ballast%.%u") and type(mt) == "table" then
    for _, mm in ipairs{ "__gc", "__tostring", "__len", "__index", "__add", "__sub", "__mul" } do
      local f = rawget(mt, mm)
      if type(f) == "function" then
        for _, b in ipairs(BAD) do
          if type(b[2]) ~= "userdata" or getmetatable(b[2]) ~= mt then
            ncalls = ncalls + 1
            local ok, err = pcall(f, b[2], "n")
            if not ok and (type(err) ~= "string" or err:find("bad argument #%-")) then
              report(name .. mm, name .. "." .. mm .. "(" .. b[1] .. "): " .. tostring(err))
            end
          end
        end
      end
    end
  end
end

-- history methods of a freed simulation; objects of a freed model or profile
do
  local s, sm, smodes = fresh_sim()
  local h = s:run()
  local fld = h:field{ index = 1 }
  free(s)
  for _, k in ipairs{ "field", "fields", "write_csv", "write_pvd", "plot", "animate" } do
    local ok, err = call("history:" .. k, h, pack({ index = 1 }))
    if ok or not freed_ok(err) then report("history:" .. k .. "|gc", "history:" .. k .. " of a freed Simulation: " .. tostring(err)) end
  end
  for _, k in ipairs{ "displacements", "field", "u" } do
    local ok, err = call("Field:" .. k, fld, pack("uz"))
    if not ok then check_error(err, "Field:" .. k, k, nil, "Field:" .. k .. " of a freed Simulation") end
  end
  -- a simulation, modes, result and selection outliving their model
  local s2 = ballast.simulation{ model = sm, modes = smodes, progress = false,
    loads = { { path = { 1, 2, 3 }, force = { 0, 0, -1 }, speed = 1 } }, t_end = 0.002, dt = 1e-3 }
  local bm = block_model()
  local bres, bsel = bm:solve_static(), bm:select{ plane = { point = { 0, 0, 1 }, normal = { 0, 0, 1 } } }
  free(sm)
  free(bm)
  local deps = {
    { "Simulation:run", s2, pack() }, { "Simulation:state", s2, pack() },
    { "Modes:participation", smodes, pack("z", sm) }, { "Modes:displacements", smodes, pack({ 1, 0, 0, 0 }) },
    { "Modes:write_vtu", smodes, pack(tmp("torture_dep.vtu"), sm) },
    { "Selection:nodes", bsel, pack() }, { "Selection:list", bsel, pack() },
    { "StaticResult:u", bres, pack(1) }, { "StaticResult:field", bres, pack("uz") },
  }
  for _, d in ipairs(deps) do
    local ok, err = call(d[1], d[2], d[3])
    if not ok then check_error(err, d[1], shortname(d[1]), nil, d[1] .. " with its model freed") end
  end
  local ok, err = call("ballast.render", nil, pack({ model = bm, out = tmp("torture_freed.png") }))
  if ok or not freed_ok(err) then report("render|gcmodel", "ballast.render of a freed Model: " .. tostring(err)) end
  local pr = c.profile{ points = { { -0.03, 0.002 }, { 0, 0 }, { 0.03, 0.002 } }, kind = "rail" }
  local rl = c.rail{ profile = pr, x = { 0, 1, 2 } }
  free(pr)
  local ok2, err2 = call("Rail:set_state", rl, pack({ q = { 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0 } }))
  if not ok2 then check_error(err2, "Rail:set_state", "set_state", nil, "Rail:set_state with its profile freed") end
end

-- ---- callbacks that free or re-enter the object that calls them ---------------------------
-- (found by hand after the storm: Model:select's where, a System's force function, a
-- render_sequence frames function, a Rail or simulation outliving its freed Profile/Model)
do
  local function must_raise(what, pat, f)
    ncalls = ncalls + 1
    local ok, err = pcall(f)
    if ok then report(what, what .. ": no error")
    elseif not tostring(err):find(pat) then report(what, what .. ": " .. tostring(err) .. " (want " .. pat .. ")") end
  end
  local m1 = beam_model()
  must_raise("select where frees the model", "freed ballast.Model",
    function() return m1:select{ where = function() free(m1); return true end } end)
  local m2 = beam_model()
  ncalls = ncalls + 1
  T.eq(#m2:select{ where = function(x)
    m2:beam{ from = { 0, 5 + x, 0 }, to = { 1, 5 + x, 0 }, n = 20, section = "sq", material = "steel" }
    return true end }, 5, "select where growing the model: the 5 nodes it started with")
  local s1 = ballast.system{ dt = 1e-3 }
  local b1 = s1:rigid{ mass = 1, inertia = { 1, 1, 1 } }
  s1:force{ body = b1, value = function() s1:run{ duration = 0.01, progress = false }; return { 0, 0, 1 } end }
  must_raise("force callback runs its system", "the system is running",
    function() return s1:run{ duration = 0.005, progress = false } end)
  local s2 = ballast.system{ dt = 1e-3 }
  local b2 = s2:rigid{ mass = 1, inertia = { 1, 1, 1 } }
  s2:force{ body = b2, value = function() free(s2); return { 0, 0, 1 } end }
  must_raise("force callback frees its system", "cannot free a running system",
    function() return s2:step(2) end)
  T.check(s2:time() >= 0, "the system survives a callback that tried to free it")
  local m3 = beam_model()
  must_raise("render_sequence frames function frees the model", "freed ballast.Model", function()
    return ballast.render_sequence{ model = m3, count = 2, size = { 16, 16 }, out = tmp("torture_re.png"),
      frames = function() free(m3); return {} end } end)
  local s3, sm3, smodes3 = fresh_sim()
  local h3 = s3:run()
  free(sm3)
  must_raise("history:field with its model freed", "freed ballast.Model", function() return h3:field{ index = 1 } end)
  free(smodes3)
  local pr = c.profile{ points = { { -0.03, 0.002 }, { 0, 0 }, { 0.03, 0.002 } }, kind = "rail" }
  local rl = c.rail{ profile = pr, x = { 0, 1, 2 } }
  free(pr)
  must_raise("wheel_rail on a Rail whose Profile was freed", "freed ballast.Profile", function()
    return c.wheel_rail{ rail = rl, wheel = Pcone, position = { 1, -0.75, 0.46 } } end)
end

-- ---- the pure-Lua library (scripts/*.lua): wrong types only (a valid table builds a model) ----
local seen_tables = {}   -- bridge.probe is track.probe: tortured (and named) once
for _, mod in ipairs{ "track", "bridge", "study", "pretty" } do
  local M = require("ballast." .. mod)
  local fns = {}
  local function collect(t, prefix)
    for k, v in pairs(t) do
      if type(k) == "string" and not k:match("^_") then
        if type(v) == "function" then fns[#fns + 1] = { prefix .. k, v }
        elseif type(v) == "table" and prefix == mod .. "." and not seen_tables[v] then
          seen_tables[v] = true
          collect(v, prefix .. k .. ".")
        end
      end
    end
  end
  if type(M) == "table" then collect(M, mod .. ".") else fns[1] = { "ballast." .. mod, M } end
  table.sort(fns, function(x, y) return x[1] < y[1] end)
  for _, f in ipairs(fns) do
    for _, b in ipairs(BAD) do
      -- nil and {} are valid calls of the builders (a full default model: too slow here)
      if b[1] ~= "nil" and b[1] ~= "{}" then
        ncalls = ncalls + 1
        local ok, err = pcall(f[2], b[2])
        if not ok then check_error(err, f[1], f[1]:match("[%w_]+$"), nil, f[1] .. "(" .. b[1] .. ")",
                                   { "ballast." .. f[1] }) end
      end
    end
  end
end

-- ---- counts and durations: refused with the field named, never truncated or hung ----------
local function refuses(f, pat, what)
  ncalls = ncalls + 1
  if TRACE2 then io.stderr:write("   refuses ", what, "\n") end
  local ok, err = pcall(f)
  if ok then report(what, what .. ": accepted")
  elseif not tostring(err):find(pat) then report(what, what .. ": " .. tostring(err) .. " (want " .. pat .. ")") end
end
if not ballast.mpi.available then
  refuses(function() return VM:modal{ count = 2, backend = "slepc" } end, "built without MPI",
          "Model:modal{backend = 'slepc'} in a build without MPI")
end
refuses(function() return Vsys:step(1e12) end, "step count", "System:step(1e12)")
refuses(function() return Vsys:step(2 ^ 32 + 1) end, "step count", "System:step(2^32+1)")
refuses(function() return Vsys:step(-1) end, "step count", "System:step(-1)")
refuses(function() return Vsys:step(1.5) end, "integer", "System:step(1.5)")
refuses(function() return Vsys:run{ t_end = 1e300, progress = false } end, "steps", "System:run{t_end = 1e300}")
refuses(function() return Vsys:run{ duration = 1, every = 1e-320, progress = false } end, "every", "System:run{every = 1e-320}")
refuses(function() return V:modal{ count = 2 ^ 32 + 1, check = false } end, "count", "Model:modal{count = 2^32 + 1}")
refuses(function() return V:modal{ count = 1.5, check = false } end, "count", "Model:modal{count = 1.5}")
refuses(function() return V:beam{ from = { 0, 9, 0 }, to = { 1, 9, 0 }, n = 1e9, section = "sq", material = "steel" } end,
  "field 'n' must be an integer in 1..1000000, got 1000000000", "Model:beam{n = 1e9}")
refuses(function() return V:beam{ from = { 0, 9, 0 }, to = { 1, 9, 0 }, n = 2 ^ 32 + 1, section = "sq", material = "steel" } end,
  "'n'", "Model:beam{n = 2^32+1}")
refuses(function() return V:block{ box = { { 0, 9, 0 }, { 1, 10, 1 } }, n = { 2 ^ 20, 2 ^ 20, 2 ^ 20 }, material = "steel" } end,
  "%f[%w]n%f[^%w]", "Model:block{n = 2^20 each}")
refuses(function() return V:section{ name = "bad_k", A = 0.01, Iyy = 1e-5, Izz = 1e-5, J = 2e-5, k = NaN } end,
  "'k'", "Model:section{k = NaN}")
refuses(function() return V:select{ near = { 0, 0, 0 }, tol = NaN } end, "'tol'", "Model:select{tol = NaN}")
refuses(function() return c.profile{ points = { { -0.03, 0.002 }, { 0, 0 }, { 0.03, 0.002 } }, smooth = NaN } end,
  "'smooth'", "profile{smooth = NaN}")
refuses(function() return c.rail{ profile = Vprof, x = { 0, 1, 2 }, side = "left", Y0 = math.huge } end,
  "'Y0'", "rail{Y0 = inf}")
refuses(function() return ballast.simulation((function() local a = sim_args(); a.t_end = 1e300; return a end)()) end,
  "steps", "ballast.simulation{t_end = 1e300}")
do -- a simulation sampled finer than its step records every step (no 1e320 rows)
  local a = sim_args()
  a.every = 1e-320
  ncalls = ncalls + 1
  T.eq(#ballast.simulation(a):run().t, 5, "ballast.simulation{every = 1e-320}: one row per step")
end
refuses(function() return Vsim:step(1e12) end, "step count", "Simulation:step(1e12)")
do
  -- Model:mass is the method (m.mass used to be a property that hid it)
  local mm = beam_model()
  T.eq(type(mm.mass), "function", "m.mass is the method Model:mass")
  T.eq(mm:mass{ at = 1, m = 2 }, 1, "Model:mass adds a point mass")
end

-- ---- state survives -----------------------------------------------------------------------
do
  local again = P:modal{ count = 4, check = false }
  for i = 1, 4 do T.eq(again.frequencies[i], f_before[i], "pristine model: frequency " .. i .. " unchanged") end
  for i = 1, 4 do T.eq(Pmodes.frequencies[i], f_before[i], "pristine modes: frequency " .. i .. " unchanged") end
  local r2 = PB:solve_static()
  local top = PB:select{ plane = { point = { 0, 0, 1 }, normal = { 0, 0, 1 } } }:list()[1]
  T.eq(select(3, r2:u(top)), uz_before, "pristine block: static deflection unchanged")
  T.eq(select(3, Pres:u(top)), uz_before, "pristine result unchanged")
  local wr = c.wheel_rail(wheel_rail_args())
  T.eq(wr.status, "contact", "pristine contact: still in contact (" .. tostring(wr.status) .. ")")
  T.eq(wr.contacts[1] and wr.contacts[1].N, N_before, "pristine contact: normal force unchanged")
  local o = ballast.options()
  T.check(o.memory > 0 or OPTS0.memory == 0, "ballast.options memory budget restored after its storm")
  T.eq(o.quiet, OPTS0.quiet, "ballast.options quiet restored")
  -- the victims still work
  T.check(V:count("beam") >= 4, "victim model still answers")
  local vm = beam_model()
  T.check(vm:modal{ count = 2, check = false }.frequencies[1] > 0, "a new modal solve after the storm")
  T.check(Vsys:time() >= 0, "victim system still answers")
  T.check(ballast.simulation(sim_args()):run().t ~= nil, "a new simulation after the storm")
end

flush_reports()
do
  local fns, tabled = {}, {}
  for _, e in ipairs(ENTRIES) do
    fns[e[1]] = true
    for _, v in ipairs(e.args or {}) do if is_params(v) then tabled[e[1]] = true end end
  end
  local nf, nt = 0, 0
  for _ in pairs(fns) do nf = nf + 1 end
  for _ in pairs(tabled) do nt = nt + 1 end
  print(string.format("torture: %d functions and methods, %d of them take a parameter table", nf, nt))
end
print("torture calls:", ncalls, string.format("(%.1f s)", ballast.clock() - t0))
T.done()
