-- quickstart.lua: a first finite-element model in a few lines.
--
-- One rail of the seed's verification track (Table I: E = 210 GPa, Iyy = 2010e-8 m^4,
-- A = 64.5e-4 m^2, shear coefficient 0.34, rho = 7700 kg/m^3) as Timoshenko beam elements
-- on rail pads every 0.65 m (spring-dampers to the ground, K = 26.5e7 N/m, C = 4.6e4 N s/m),
-- 39 m long, under a 100 kN wheel load in its middle: once right above a pad, once midway
-- between two pads.  ballast solves the static deflection and compares it with the closed
-- form of a beam on a continuous (Winkler) foundation of modulus k = K / spacing
-- (Hetenyi 1946, "Beams on Elastic Foundation", eq. 13):
--   beta = (k / (4 E I))^(1/4),  w(x) = P beta / (2 k) e^(-beta |x|) (cos beta|x| + sin beta|x|).
-- With the wheel above a pad the FE deflection equals the smeared closed form to ~1 %; midway
-- between pads the rail sags ~40 % more: the FE model resolves what the closed form cannot,
-- the support spacing.  It then computes the rail's lowest modes.
-- Writes quickstart_deflection.png (plot), quickstart_rail.png (render of the deformed
-- rail), quickstart_deflection.csv.
--   ballast examples/quickstart.lua [output-dir]            (default ballast-out/)
local outdir = arg and arg[1] or os.getenv("BALLAST_OUT") or "ballast-out"
os.execute("mkdir -p '" .. outdir .. "'")

local rail = { E = 210e9, nu = 0.3, rho = 7700, A = 64.5e-4, Iyy = 2010e-8, Izz = 326e-8,
               J = 1.7e-6, k = 0.34 }                         -- seed Table I
local pad = { K = 26.5e7, C = 4.6e4, spacing = 0.65 }         -- seed Table I
local P, npads, per_bay = 100e3, 61, 8                        -- load [N], pads, elements per bay
local L = (npads - 1) * pad.spacing                           -- 39 m

-- Build the rail on pads; `shift` moves the load from above the middle pad (0) towards the
-- next pad (0.5 = mid-span).  Returns the model, the loaded node and the rail nodes.
local function build(shift)
  local m = ballast.model()
  m:material{ name = "rail", E = rail.E, nu = rail.nu, rho = rail.rho }
  m:section{ name = "rail", A = rail.A, Iyy = rail.Iyy, Izz = rail.Izz, J = rail.J, k = rail.k,
             orient = { 0, 1, 0 } }                            -- local y horizontal: Iyy vertical
  local x0 = -L / 2 + shift * pad.spacing                      -- the load stays at x = 0
  local r = m:beam{ from = { x0, 0, 0 }, to = { x0 + L, 0, 0 }, n = (npads - 1) * per_bay,
                    section = "rail", material = "rail", part = "rail" }
  for i = 0, npads - 1 do
    local at = m:select{ near = { x0 + i * pad.spacing, 0, 0 } }
    m:spring{ a = at, ground = true, k = pad.K, c = pad.C, dir = "z", part = "pads" }
    m:spring{ a = at, ground = true, k = pad.K, c = pad.C, dir = "y", part = "pads" }
  end
  m:fix{ nodes = r, dof = "ux,rx" }                            -- no axial/torsion load here
  local load = m:select{ near = { 0, 0, 0 } }
  m:load{ nodes = load, force = { 0, 0, -P } }
  return m, load[1], r
end

-- closed form (smeared pads)
local EI, k = rail.E * rail.Iyy, pad.K / pad.spacing
local beta = (k / (4 * EI)) ^ 0.25
local function winkler(x)
  local bx = beta * math.abs(x)
  return -P * beta / (2 * k) * math.exp(-bx) * (math.cos(bx) + math.sin(bx))
end

local cases, series, csv = { { 0, "FE, load above a pad" }, { 0.5, "FE, load between pads" } }, {}, {}
local w0 = {}
for c, case in ipairs(cases) do
  local m, at, r = build(case[1])
  if c == 1 then print(m) end
  local res = m:solve_static()
  local _, _, uz = res:u(at)
  w0[c] = uz
  local xs, ws = {}, {}
  for _, i in ipairs(r:list()) do
    local x = m:node(i)
    if math.abs(x) <= 4 then
      local _, _, u = res:u(i)
      xs[#xs + 1], ws[#ws + 1] = x, u * 1e3
    end
  end
  series[c] = { x = xs, y = ws, label = case[2] }
  csv[c] = { xs, ws }
  if c == 1 then
    ballast.render{ model = m, deform = res, scale = "auto", field = "uz", field_scale = 1e3,
                    units = "mm", title = "rail on pads: 100 kN above a pad",
                    size = { 1200, 500 }, out = outdir .. "/quickstart_rail.png" }
    local modes = m:modal{ count = 6, check = false }
    local f = modes.frequencies
    print(string.format("lowest modes of the rail on its pads: %.1f %.1f %.1f Hz", f[1], f[2], f[3]))
  end
end
local xw, ww = {}, {}
for i = 0, 160 do xw[i + 1] = -4 + i * 0.05; ww[i + 1] = winkler(xw[i + 1]) * 1e3 end
series[3] = { x = xw, y = ww, label = "Winkler closed form (pads smeared)", dashed = true }
ballast.plot{ series = series, xlabel = "distance from the wheel x [m]",
              ylabel = "rail deflection uz [mm]", title = "rail on pads under a 100 kN wheel",
              legend = "lower right", out = outdir .. "/quickstart_deflection.png" }

local path = outdir .. "/quickstart_deflection.csv"
local f = assert(io.open(path .. ".tmp", "w"))
f:write("x_m,uz_above_pad_mm,x_m,uz_between_pads_mm\n")
for i = 1, math.max(#csv[1][1], #csv[2][1]) do
  f:write(string.format("%s,%s,%s,%s\n", csv[1][1][i] or "", csv[1][2][i] or "", csv[2][1][i] or "",
                        csv[2][2][i] or ""))
end
f:close()
assert(os.rename(path .. ".tmp", path))

print(string.format("ballast %s quick start: rail on pads (seed Table I), P = %.0f kN", ballast.version, P / 1e3))
print(string.format("  deflection under the wheel: %.3f mm above a pad, %.3f mm between pads (FE, %+.0f %%);",
                    -w0[1] * 1e3, -w0[2] * 1e3, 100 * (w0[2] / w0[1] - 1)))
print(string.format("  Winkler closed form P beta/(2k) = %.3f mm (k = K/spacing = %.4g N/m^2, beta = %.3f 1/m)",
                    P * beta / (2 * k) * 1e3, k, beta))
print("  wrote " .. outdir .. "/quickstart_deflection.png (plot), quickstart_rail.png (render), quickstart_deflection.csv")
