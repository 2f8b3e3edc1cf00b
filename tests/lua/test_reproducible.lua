-- test_reproducible.lua: every builder and reader numbers nodes and elements the same way in
-- every process (issue 13: the pads of the two rails swapped places from one process to the
-- next, because the builder iterated over the string-keyed rails table with pairs(), whose
-- order follows Lua's per-process hash seed).  Each builder runs in several fresh `ballast`
-- processes; their model fingerprints (the hash a .modes file is checked against) and pad
-- connectivity must equal this process's.  Then modes saved by one process reload in another
-- with a freshly built model.  (With the old pairs() loop two processes disagreed half of
-- the time: 6 processes all agreeing by chance had a probability of 1/32.)
local T = dofile(os.getenv("BALLAST_SOURCE") .. "/tests/lua/testlib.lua")
local BIN = assert(os.getenv("BALLAST_BIN"), "BALLAST_BIN not set")
local ballast = require "ballast"
local track = require "ballast.track"
local bridge = require "ballast.bridge"

local BUILDERS = {
  ballasted = [[track.ballasted{ resolution = 0.3 }]],
  unsupported = [[track.ballasted{ resolution = 0.3, unsupported = { 6 } }]],
  recuero = [[track.recuero{ resolution = 0.5 }]],
  bridge = [[bridge.approach{ slab = "inclined", resolution = 0.3, approach = 6, span = 6,
                               after = 3, slab_spec = { length = 3 } }]],
  import = [[ballast.import(os.getenv("BALLAST_SOURCE") .. "/tests/data/mixed.inp")]],
}
local NAMES = { "ballasted", "unsupported", "recuero", "bridge", "import" }

-- The pad springs' node pairs in element order (what swapped).
local function pads(m)
  local s = {}
  for e = 1, m.nelements do
    local el = m:element(e)
    if el.type == "spring" then s[#s + 1] = el.nodes[1] .. "-" .. (el.nodes[2] or "g") .. el.dir end
  end
  return table.concat(s, " ")
end

local PRELUDE = [[local ballast = require "ballast"; local track = require "ballast.track"
local bridge = require "ballast.bridge"
]]

local function child(code)
  local path = T.tmp("repro_child.lua")
  local f = assert(io.open(path, "w"))
  f:write(PRELUDE, code)
  f:close()
  local p = assert(io.popen(BIN .. " -q " .. path .. " 2>&1"))
  local out = p:read("a")
  p:close()
  return out
end

-- this process
local want = {}
local src = { "local out = {}" }
for _, name in ipairs(NAMES) do
  local m = load("local ballast, track, bridge = ...; return " .. BUILDERS[name])(ballast, track, bridge)
  want[name] = m:fingerprint() .. " " .. pads(m)
  src[#src + 1] = string.format("do local m = %s; out[#out + 1] = %q .. '=' .. m:fingerprint() .. ' ' .. (PADS)(m) end",
                                BUILDERS[name], name)
end
-- the child needs the same pads() function
local pads_src = [[function(m)
  local s = {}
  for e = 1, m.nelements do
    local el = m:element(e)
    if el.type == "spring" then s[#s + 1] = el.nodes[1] .. "-" .. (el.nodes[2] or "g") .. el.dir end
  end
  return table.concat(s, " ")
end]]
local code = table.concat(src, "\n"):gsub("%(PADS%)", function() return "(" .. pads_src .. ")" end)
  .. "\nfor _, l in ipairs(out) do print(l) end\n"

local NPROC = 6
local agree = {}
for _ = 1, NPROC do
  local out = child(code)
  for line in out:gmatch("[^\n]+") do
    local name, rest = line:match("^(%w+)=(.*)$")
    if name then agree[name] = (agree[name] or 0) + (rest == want[name] and 1 or 0) end
  end
end
for _, name in ipairs(NAMES) do
  T.eq(agree[name], NPROC, name .. ": fingerprint and pad order equal in " .. NPROC .. " fresh processes")
end
T.check(want.ballasted ~= want.unsupported, "the fingerprint sees the removed pads")

-- modes saved by one process reload in another with a freshly built model
local mfile = T.tmp("repro.modes")
os.remove(mfile)
local out = child(string.format([[local m = %s
m:modal{ count = 4, check = false }:save(%q)
print("saved")]], BUILDERS.ballasted, mfile))
T.check(out:find("saved"), "child saved the modes: " .. out)
local fresh = track.ballasted{ resolution = 0.3 }
local ok, md = pcall(ballast.load_modes, mfile, fresh)
T.check(ok, "modes of another process reload: " .. tostring(md))
if ok then T.eq(md.count, 4, "reloaded mode count") end
out = child(string.format([[local m = %s
local md = ballast.load_modes(%q, m)
print("reloaded", #md)]], BUILDERS.ballasted, mfile))
T.check(out:find("reloaded\t4"), "and in a third process: " .. out)
T.done()
