-- test_util.lua: ballast.checkopts, options, progress objects, pretty printing, the
-- ballast.* module searcher.
local T = dofile(os.getenv("BALLAST_SOURCE") .. "/tests/lua/testlib.lua")

-- checkopts: accepted keys pass and the table is returned
local p = { a = 1, b = 2 }
T.eq(ballast.checkopts(p, { "a", "b", "c" }, "f"), p, "checkopts returns its table")
T.raises(function() ballast.checkopts({ zz = 1 }, { "a", "b" }, "fn") end,
  "fn: unknown parameter 'zz'; accepted: a, b", "no suggestion when far")
T.raises(function() ballast.checkopts({ [1] = 5 }, { "a" }, "fn") end,
  "parameter keys must be names, got a number key", "positional values rejected")
T.raises(function() ballast.checkopts(42, { "a" }, "fn") end,
  "fn: expected a parameter table, got number", "non-table")

-- options: validated like every API
local o = ballast.options()
T.eq(type(o.quiet), "boolean", "options().quiet")
T.raises(function() ballast.options{ quite = true } end, "did you mean 'quiet'", "options typo")
T.raises(function() ballast.options{ progress = "fancy" } end,
  "field 'progress' is \"fancy\"; expected one of \"auto\", \"line\", \"bar\"", "enum check")
T.raises(function() ballast.options{ quiet = 1 } end, "field 'quiet' must be a boolean, got number",
  "type check")
ballast.options{ quiet = true }
T.eq(ballast.options().quiet, true, "quiet set")

-- progress object (quiet: no output) and its errors
local pr = ballast.progress{ label = "loop", total = 10, unit = "steps" }
for i = 1, 10 do pr:update(i) end
pr:done()
T.check(tostring(pr):find("Progress: loop"), "progress tostring")
T.raises(function() ballast.progress{ totl = 3 } end, "did you mean 'total'", "progress typo")

-- memory and stats tables
local m = ballast.memory()
T.check(m.current >= 0 and m.peak >= m.current, "memory accounting fields")
T.eq(type(ballast.stats()), "table", "stats table")

-- pretty printer: sorted keys, nesting, cycles, floats
local pretty = require "ballast.pretty"
T.eq(pretty({ b = 2, a = 1.5, 3 }), "{ 3, a = 1.5, b = 2 }", "pretty sorted keys")
T.eq(pretty({ x = { y = { z = 1 } } }):match("^{ x = { y = table: "), "{ x = { y = table: ", "depth limit")
local cyc = {}; cyc.self = cyc
T.check(pretty(cyc, { depth = 5 }):find("<cycle>"), "cycles")
T.eq(pretty("s"), '"s"', "strings quoted")

-- searcher: missing ballast module is a clear error
T.raises(function() require "ballast.nonexistent_module" end, "no ballast script", "missing module")

-- ballast.clock: a monotonic wall clock (checked against the shell's sleep)
do
  local t0 = ballast.clock()
  os.execute("sleep 0.2")
  local dt = ballast.clock() - t0
  T.check(dt >= 0.19 and dt < 5, "ballast.clock measures a 0.2 s sleep: " .. dt)
end

T.done()
