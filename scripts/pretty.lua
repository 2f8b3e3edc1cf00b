-- ballast.pretty: readable printing of values for the REPL (and for scripts).
--
-- Tables are printed as constructors with sorted keys, nested to `depth` levels (default
-- 2), long arrays elided after `max_items` entries (default 20); values with a __tostring
-- metamethod (every ballast object) print through it; numbers use %.6g; functions of the
-- ballast API print their name ("function: ballast.import", "function: Model:block").
--   local pretty = require "ballast.pretty"
--   print(pretty({a = 1, b = {2, 3}}))   --> { a = 1, b = { 2, 3 } }
local function is_ident(s)
  return type(s) == "string" and s:match("^[%a_][%w_]*$") ~= nil
end

local function function_name(f)
  local ok, help = pcall(require, "ballast.help")
  local name = ok and type(help) == "table" and help._name(f)
  return name and ("function: " .. name) or tostring(f)
end

local function scalar(v)
  local t = type(v)
  if t == "string" then return string.format("%q", v) end
  if t == "function" then return function_name(v) end
  if math.type(v) == "float" then return string.format("%.6g", v) end
  if t == "number" or t == "boolean" or t == "nil" then return tostring(v) end
  local mt = getmetatable(v)
  if type(mt) == "table" and mt.__tostring then return tostring(v) end
  return nil
end

local function pretty(v, opts, level, seen)
  opts = opts or {}
  local depth, max_items = opts.depth or 2, opts.max_items or 20
  level, seen = level or 0, seen or {}
  local s = scalar(v)
  if s then return s end
  if type(v) ~= "table" then return tostring(v) end
  if seen[v] then return "<cycle>" end
  if level >= depth then return tostring(v) end
  seen[v] = true
  local parts, n = {}, #v
  for i = 1, math.min(n, max_items) do parts[#parts + 1] = pretty(v[i], opts, level + 1, seen) end
  if n > max_items then parts[#parts + 1] = string.format("... (%d items)", n) end
  local keys = {}
  for k in pairs(v) do
    if not (math.type(k) == "integer" and k >= 1 and k <= n) then keys[#keys + 1] = k end
  end
  table.sort(keys, function(a, b)
    local ta, tb = type(a), type(b)
    if ta ~= tb then return ta < tb end
    if ta == "string" or ta == "number" then return a < b end
    return tostring(a) < tostring(b)
  end)
  for i, k in ipairs(keys) do
    if i > max_items then parts[#parts + 1] = string.format("... (%d keys)", #keys); break end
    local ks = is_ident(k) and k or ("[" .. (scalar(k) or tostring(k)) .. "]")
    parts[#parts + 1] = ks .. " = " .. pretty(v[k], opts, level + 1, seen)
  end
  seen[v] = nil
  if #parts == 0 then return "{}" end
  return "{ " .. table.concat(parts, ", ") .. " }"
end

return pretty
