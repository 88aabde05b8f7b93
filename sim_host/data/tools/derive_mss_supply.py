#!/usr/bin/env python3
"""Derives the 6-DOF vessel file of the MSS ShipX offshore supply vessel, unscaled (Lpp 82.8 m).

Data: sim_host/data/vessels/mss_supply_shipx.json (MSS HYDRO/vessels_shipx/supply, supply.mat and
supplyABC.mat, MIT licence, sim_host/data/vessels/LICENSE-MSS.txt). No scaling (lambda = 1): the
fluid memory and the wave tables go through the same functions as the 76.2 m paper ship
(derive_paper_ship.fluid_memory and wave_tables), which leave every value unchanged at lambda = 1.

Method (every number in the output names its source):
  * Rigid body: ShipX mass (main.m) and the ShipX rigid-body mass matrix MRB about the CO as
    given (state_space.MRB == MRB). The CO is the MSS origin: Lpp/2, centreline, waterline; the CG
    is at r_g = [-5.386, 0, -1.300] m from it (state_space.r_g, MSS vessel2ss.m 'vector from O to
    G'), i.e. 5.39 m aft of midship and 1.30 m above the waterline. MRB has the couplings of
    Fossen 2021 eq. 3.44 for that r_g (checked below).
  * A(inf): the ShipX/MSS state-space file's MA (vessel2ss.m identifies A(inf) with FDIRadMod
    for the pairs (1,1) (2,2) (2,4) (2,6) (3,3) (3,5) (4,4) (4,6) (5,5) (6,6); the transposed
    entries (4,2) (5,3) (6,2) (6,4) are left at the raw A(w_max) = A(3.14 rad/s) there, checked
    below). The identified upper entry is used for both (A is symmetric in potential theory, and
    the memory pair (j,i) is a copy of (i,j) fitted together with that A(inf)). The paper-ship
    script averages the two instead; here the sway-yaw entry differs by 1.7 % from the average.
  * Fluid memory: ShipX state-space pairs unchanged; placeholder pairs (1,3), (1,5), (3,1), (5,1)
    with Ar = 0, Cr = 0 are dropped. Their zero-frequency damping K(0) = Dr - Cr Ar^-1 Br is ~0
    (potential damping vanishes at w = 0), their zero-frequency added mass is -Cr Ar^-2 Br.
  * Linear damping (surge, sway, yaw, roll): ShipX's viscous damping Bv. For DOFs 1, 2, 6 the
    tabulated Bv_ii(w) is exactly beta_i exp(-alpha w) with alpha = 1 s/rad; the constant D_ii is
    Bv_ii(0) = beta_i, as MSS vessel2ss.m prescribes ('viscous damping Bv(w) = beta * exp(-alpha
    * w) should be added as a constant damping matrix in the time domain, that is: Bv(0) =
    beta'). The potential damping is not added: the fluid memory carries it (and at the lowest
    ShipX frequency, 0.105 rad/s, it is below 0.13 % of Bv anyway). Roll: ShipX Bv44 (constant
    3.0e7 over frequency). Heave, pitch: potential damping only (fluid memory).
  * Restoring: ShipX state_space.G (= C(w_max)) unchanged; G44 = m g GM_T to 0.013 % (checked
    below; ShipX GM_T is rounded to 1 mm).
  * Quadratic damping: surge ITTC-1957 friction at 2 m/s with ShipX main.S; sway/yaw cross-flow
    drag with the 2-D coefficient interpolated in MSS HYDRO/Hoerner.m's table at B/(2T) = 1.6.
  * Wind: Blendermann (1994) offshore-supply-vessel coefficients (MSS blendermann94.m, row 11);
    the areas are estimates (the ShipX data have no above-water geometry): the mean heights of the
    76.2 m paper ship's estimates (9.0 m over the beam, 6.0 m over the length) applied to this
    hull's beam and Lpp, its centroid and LOA estimates scaled with the length.
  * Wave force RAO and drift: ShipX zero-speed tables, unchanged.

The script also reports the 3-DOF low-frequency model the file implies for the plant, on DOFs
surge, sway, yaw: M_lf = MRB + A(inf) + memory zero-frequency added mass, D_lf = linear damping
(recomputed from the written file, as the plant loads it).

Run from the repository root:  python3 sim_host/data/tools/derive_mss_supply.py
Standard library only (any python3).
"""
import json
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from derive_paper_ship import H, fluid_memory, solve, wave_tables  # noqa: E402

SHIPX = os.path.join(HERE, "..", "vessels", "mss_supply_shipx.json")
OUT = os.path.join(HERE, "..", "vessels", "mss_supply_82m_6dof.json")

LAM = 1.0  # no scaling
# Pairs (1-based) whose A(inf) MSS vessel2ss.m identifies for VERES data (idx_M, idx_N there).
FDI_PAIRS = ((1, 1), (2, 2), (2, 4), (2, 6), (3, 3), (3, 5), (4, 4), (4, 6), (5, 5), (6, 6))
# Two rows of MSS HYDRO/Hoerner.m's digitised 2-D cross-flow drag table [B/(2T), C_D] that
# bracket this hull's B/(2T) = 1.6 (Leite et al. 1998, as digitised by Fossen).
HOERNER_BRACKET = ((1.30807, 0.759941), (1.63918, 0.691442))
NU_WATER = 1.19e-6  # kinematic viscosity of sea water at 15 C, m^2/s (as derive_paper_ship.py)


def close(a, b, rel=1e-6, abs_tol=0.0):
    return abs(a - b) <= max(rel * max(abs(a), abs(b)), abs_tol)


def check(cond, what):
    if not cond:
        sys.exit("derive_mss_supply: check failed: " + what)


def sym_eigenvalues(a):
    """Eigenvalues of a small symmetric matrix (cyclic Jacobi), ascending."""
    n = len(a)
    m = [list(map(float, row)) for row in a]
    for _ in range(100):
        off = sum(m[i][j] ** 2 for i in range(n) for j in range(n) if i != j)
        scale = sum(m[i][i] ** 2 for i in range(n))
        if off <= 1e-30 * scale:
            break
        for p in range(n - 1):
            for q in range(p + 1, n):
                if m[p][q] == 0.0:
                    continue
                theta = (m[q][q] - m[p][p]) / (2.0 * m[p][q])
                t = math.copysign(1.0, theta) / (abs(theta) + math.sqrt(theta * theta + 1.0))
                c = 1.0 / math.sqrt(t * t + 1.0)
                s = t * c
                for k in range(n):
                    mkp, mkq = m[k][p], m[k][q]
                    m[k][p] = c * mkp - s * mkq
                    m[k][q] = s * mkp + c * mkq
                for k in range(n):
                    mpk, mqk = m[p][k], m[q][k]
                    m[p][k] = c * mpk - s * mqk
                    m[q][k] = s * mpk + c * mqk
    return sorted(m[i][i] for i in range(n))


def symmetric_part(a):
    n = len(a)
    return [[0.5 * (a[i][j] + a[j][i]) for j in range(n)] for i in range(n)]


def low_frequency_model(doc):
    """3-DOF (surge, sway, yaw) M_lf and D_lf as the plant sees them, from a written vessel
    file: MRB + A(inf) + sum of the memory pairs' -Cr Ar^-2 Br, and the linear damping."""
    mrb = doc["rigid_body_mass_MRB"]["value"]
    ainf = doc["added_mass_infinite_frequency_Ainf"]["value"]
    dlin = doc["linear_damping_D"]["value"]
    mem = [[0.0] * 6 for _ in range(6)]
    for pr in doc["fluid_memory"]["value"]:
        z = solve(pr["Ar"], solve(pr["Ar"], pr["Br"]))
        mem[pr["i"] - 1][pr["j"] - 1] += -sum(c * zz for c, zz in zip(pr["Cr"], z))
    m_lf = [[mrb[i][j] + ainf[i][j] + mem[i][j] for j in H] for i in H]
    d_lf = [[dlin[i][j] for j in H] for i in H]
    return m_lf, d_lf, [[mem[i][j] for j in H] for i in H]


def main():
    with open(SHIPX) as f:
        sx = json.load(f)
    mn = sx["main"]
    ss = sx["state_space"]
    nfreq = len(sx["freqs"])

    # --- rigid body -------------------------------------------------------------------------
    m = mn["m"]
    mrb = [list(row) for row in ss["MRB"]]
    xg, yg, zg = ss["r_g"]
    check(mrb == sx["MRB"], "state_space.MRB == MRB")
    check(all(mrb[i][j] == mrb[j][i] for i in range(6) for j in range(6)), "MRB symmetric")
    check(all(close(mrb[k][k], m) for k in range(3)), "MRB translations == main.m")
    check(yg == 0.0 and close(xg, mn["CG"][0]) and close(zg, mn["T"] - mn["CG"][2]),
          "r_g = [CG_x, 0, T - CG_z]")
    # Fossen 2021 eq. 3.44 couplings, -m S(r_g) and its transpose
    check(close(mrb[0][4], m * zg) and close(mrb[1][3], -m * zg) and close(mrb[1][5], m * xg)
          and close(mrb[2][4], -m * xg) and close(mrb[3][5], -m * xg * zg),
          "MRB couplings match r_g (Fossen 2021 eq. 3.44)")
    check(close(mrb[3][3], m * mn["k44"] ** 2) and close(mrb[4][4], m * (mn["k55"] ** 2 + xg ** 2))
          and close(mrb[5][5], m * (mn["k66"] ** 2 + xg ** 2)), "MRB inertias match k44, k55, k66")
    check(close(m, mn["rho"] * mn["nabla"]), "main.m = rho nabla")

    # --- A(inf) -----------------------------------------------------------------------------
    a_raw = sx["A_added_mass"]
    ainf = [list(row) for row in ss["MA_infinite_frequency"]]
    mirrored = []
    for (i, j) in FDI_PAIRS:
        i, j = i - 1, j - 1
        if i == j:
            continue
        check(close(ainf[j][i], a_raw[j][i][nfreq - 1]),
              "MA(%d,%d) is the raw A(w_max)" % (j + 1, i + 1))
        mirrored.append((j + 1, i + 1, ainf[j][i], ainf[i][j]))
        ainf[j][i] = ainf[i][j]
    for i in range(6):
        for j in range(6):
            check(ainf[i][j] == ainf[j][i], "A(inf) symmetric after mirroring")

    # --- fluid memory -----------------------------------------------------------------------
    memory, mem_lf = fluid_memory(ss, LAM)
    for pr in memory:
        k0 = pr["Dr"] - sum(c * y for c, y in zip(pr["Cr"], solve(pr["Ar"], pr["Br"])))
        check(abs(k0) < 1e-3, "memory K(0) ~ 0 for pair (%d,%d)" % (pr["i"], pr["j"]))

    # --- linear damping ---------------------------------------------------------------------
    w = sx["freqs"]
    bv = sx["Bv_viscous_damping"]
    bp = sx["B_potential_damping"]
    d_lin = [[0.0] * 6 for _ in range(6)]
    bv_fit = {}
    for i in H:
        alpha = math.log(bv[i][i][0] / bv[i][i][1]) / (w[1] - w[0])
        beta = bv[i][i][0] * math.exp(alpha * w[0])
        check(all(close(beta * math.exp(-alpha * w[k]), bv[i][i][k], 1e-9) for k in range(nfreq)),
              "Bv%d%d(w) = beta exp(-alpha w) at every ShipX frequency" % (i + 1, i + 1))
        check(bp[i][i][0] < 0.0013 * beta, "potential damping at w_min < 0.13 % of Bv")
        d_lin[i][i] = beta
        bv_fit[i] = (alpha, beta)
    check(all(v == bv[3][3][0] for v in bv[3][3]), "Bv44 constant over frequency")
    d_lin[3][3] = bv[3][3][0]
    for i in range(6):
        for j in range(6):
            if i != j:
                check(all(v == 0.0 for v in bv[i][j]), "Bv diagonal")

    # --- restoring --------------------------------------------------------------------------
    g_mat = [list(row) for row in ss["G"]]
    g = mn["g"]
    rho = mn["rho"]
    check(close(g_mat[3][3], m * g * mn["GM_T"], 2e-4), "G44 = m g GM_T (GM_T rounded to 1 mm)")

    # --- quadratic damping ------------------------------------------------------------------
    lpp, beam, draught = mn["Lpp"], mn["B"], mn["T"]
    re = 2.0 * lpp / NU_WATER
    cf = 0.075 / (math.log10(re) - 2.0) ** 2
    x_uu = 0.5 * rho * mn["S"] * 1.1 * cf
    b2t = beam / (2.0 * draught)
    (r0, c0), (r1, c1) = HOERNER_BRACKET
    check(r0 <= b2t <= r1, "B/(2T) inside the Hoerner bracket")
    cd_2d = c0 + (b2t - r0) / (r1 - r0) * (c1 - c0)

    # --- waves ------------------------------------------------------------------------------
    rao_amp, rao_phase, drift = wave_tables(sx, LAM)

    # --- wind (estimates) -------------------------------------------------------------------
    l_ratio = lpp / 76.2  # to the 76.2 m paper ship whose estimates are carried over
    loa = round(80.0 * l_ratio, 1)
    frontal = round(beam * 9.0, 1)
    lateral = round(lpp * 6.0, 1)
    s_l = round(8.0 * l_ratio, 1)

    shipx = "MSS ShipX supply vessel (mss_supply_shipx.json), unscaled"
    hull = "%.1f m Lpp, %.1f m beam, %.1f m draught" % (lpp, beam, draught)

    def p(value, source, unit=None):
        o = {"value": value, "source": source}
        if unit:
            o["unit"] = unit
        return o

    mirror_txt = "; ".join("(%d,%d) %.6g -> %.6g" % t for t in mirrored)
    out = {
        "format": "dp-plant vessel 1",
        "name": "MSS ShipX offshore supply vessel (Lpp 82.8 m), unscaled 6-DOF unified model",
        "derivation": __doc__.strip(),
        "conventions": "Body axes at the CO: Lpp/2, on the centreline, at the waterline (MSS "
                       "origin); the CG is at r_g = [%.4f, 0, %.4f] m from it. x forward, y "
                       "starboard, z down. DOF order surge, sway, heave, roll, pitch, yaw. "
                       "Matrices row-major [i][j]. Memory pairs (i, j) are 1-based: mu_i += Cr x "
                       "+ Dr nu_j, x' = Ar x + Br nu_j. Wave tables: headings = wave propagation "
                       "direction relative to the bow, 0 following sea, pi head sea, positive "
                       "towards starboard (MSS convention), zero forward speed." % (xg, zg),
        "froude_scale_factor": p(LAM, "unscaled: the ShipX hull itself", "1"),
        "length_m": p(lpp, "ShipX main.Lpp", "m"),
        "beam_m": p(beam, "ShipX main.B", "m"),
        "draught_m": p(draught, "ShipX main.T", "m"),
        "water_density_kg_m3": p(rho, "ShipX main.rho", "kg/m^3"),
        "gravity_m_s2": p(g, "ShipX main.g", "m/s^2"),
        "mass_kg": p(m, "ShipX main.m (rho nabla, nabla = %.2f m^3)" % mn["nabla"], "kg"),
        "rigid_body_mass_MRB": p(mrb, "ShipX state_space.MRB (= MRB) as given: about the CO, "
                                 "r_g = [%.4f, 0, %.4f] m (ShipX state_space.r_g), couplings "
                                 "-m S(r_g) of Fossen 2021 eq. 3.44 (checked by the script); "
                                 "inertias MRB44 = m k44^2, MRB55 = m (k55^2 + x_g^2), MRB66 = "
                                 "m (k66^2 + x_g^2), MRB46 = -m x_g z_g with ShipX main.k44, "
                                 "k55, k66 = %.3f, %.3f, %.3f m" % (xg, zg, mn["k44"], mn["k55"],
                                                                     mn["k66"]),
                                 "kg, kg m, kg m^2"),
        "added_mass_infinite_frequency_Ainf": p(
            ainf, "ShipX state_space.MA_infinite_frequency (MSS vessel2ss.m, A(inf) identified by "
            "FDIRadMod with the memory pairs); the transposed entries that vessel2ss.m leaves at "
            "the raw A(w_max) are replaced by the identified upper entry (symmetric, consistent "
            "with the copied memory pair): " + mirror_txt, "kg, kg m, kg m^2"),
        "linear_damping_D": p(
            d_lin, "surge, sway, yaw: Bv_ii(0) = beta_i of ShipX Bv_viscous_damping, which is "
            "exactly beta_i exp(-alpha w) with alpha = %.6g s/rad (fitted; beta = %.6g, %.6g, "
            "%.6g), as MSS vessel2ss.m prescribes ('Bv(w) = beta * exp(-alpha * w) should be "
            "added as a constant damping matrix in the time domain, that is: Bv(0) = beta'); "
            "potential damping not added (carried by the fluid memory; B_ii(0.105 rad/s) < "
            "0.13 %% of beta_i); roll: ShipX Bv44 (viscous roll damping, constant over "
            "frequency); heave/pitch: potential damping only (fluid memory); no coupled viscous "
            "terms in ShipX" % (bv_fit[0][0], bv_fit[0][1], bv_fit[1][1], bv_fit[5][1]),
            "kg/s, kg m/s, kg m^2/s"),
        "restoring_G": p(g_mat, "ShipX state_space.G (C at w_max, MSS vessel2ss.m), unchanged; "
                         "G44 = m g GM_T with ShipX GM_T = %.3f m" % mn["GM_T"],
                         "N/m, N, N m/rad"),
        "quadratic_damping": {
            "surge_Xuu_kg_m": p(x_uu, "ITTC-1957 friction 0.5 rho S (1+k) C_F, S = ShipX main.S "
                                "(%.0f m^2; MSS approximation B (Lpp + 2T)), k = 0.1, C_F at 2 m/s "
                                "(Re %.3g, nu = %.3g m^2/s)" % (mn["S"], re, NU_WATER), "kg/m"),
            "cross_flow_drag_coefficient": p(cd_2d, "Hoerner 2-D cross-flow drag at B/(2T) = "
                                             "%.3f, linear interpolation in MSS HYDRO/Hoerner.m's "
                                             "digitised table (rows %.5g and %.5g)"
                                             % (b2t, r0, r1), "1"),
            "cross_flow_strips": p(20, "strip count for the cross-flow integral over the length "
                                   "(Fossen 2021 Sec. 6.4, MSS crossFlowDrag.m)", "1"),
        },
        "fluid_memory": p(memory, shipx + ": ShipX state-space pairs unchanged; placeholder "
                          "pairs (1,3), (1,5), (3,1), (5,1) with Ar = 0, Cr = 0 omitted",
                          "Ar 1/s, Cr damping units"),
        "wave_force_rao": {
            "frequencies_rad_s": p(list(sx["forceRAO"]["w"]), "ShipX forceRAO.w", "rad/s"),
            "headings_rad": p(sx["headings"], "ShipX headings", "rad"),
            "amplitude": p(rao_amp, "ShipX forceRAO.amp, zero-speed column, unscaled",
                           "N/m, N m/m"),
            "phase_rad": p(rao_phase, "ShipX forceRAO.phase, zero speed", "rad"),
        },
        "wave_drift": {
            "frequencies_rad_s": p(list(sx["driftfrc"]["w"]), "ShipX driftfrc.w", "rad/s"),
            "headings_rad": p(sx["headings"], "ShipX headings", "rad"),
            "coefficients": p(drift, "ShipX driftfrc.amp, zero-speed column, unscaled; mean "
                              "force = sum of coefficient times amplitude^2", "N/m^2, N m/m^2"),
        },
        "wind": {
            "frontal_area_m2": p(frontal, "beam %.1f m (ShipX) x 9.0 m mean height of "
                                 "superstructure and hull above water (estimate: the ShipX data "
                                 "have no above-water geometry; same mean height as the 76.2 m "
                                 "paper ship's estimate)" % beam, "m^2"),
            "lateral_area_m2": p(lateral, "Lpp %.1f m (ShipX) x 6.0 m mean height above water "
                                 "(forecastle, bridge, open aft deck; estimate, same mean height "
                                 "as the paper ship's estimate)" % lpp, "m^2"),
            "lateral_centroid_height_m": p(5.0, "height of the lateral area's centroid above "
                                           "the waterline (estimate, as for the paper ship: "
                                           "mean heights are kept)", "m"),
            "lateral_centroid_x_m": p(s_l, "centroid of the lateral area ahead of the CO "
                                      "(forward superstructure; the paper ship's 8.0 m estimate "
                                      "times %.1f / 76.2)" % lpp, "m"),
            "length_overall_m": p(loa, "LOA estimate: the paper ship's LOA/Lpp = 80 / 76.2 "
                                  "applied to Lpp %.1f m (ShipX gives Lpp = Lwl only)" % lpp, "m"),
            "air_density_kg_m3": p(1.224, "MSS blendermann94.m, air at 20 C", "kg/m^3"),
            "blendermann_CD_t": p(0.90, "Blendermann 1994 offshore supply vessel (MSS "
                                  "blendermann94.m, vessel 11)", "1"),
            "blendermann_CD_l_AF_bow": p(0.55, "Blendermann 1994 offshore supply vessel (MSS "
                                         "blendermann94.m, vessel 11)", "1"),
            "blendermann_CD_l_AF_stern": p(0.80, "Blendermann 1994 offshore supply vessel (MSS "
                                           "blendermann94.m, vessel 11)", "1"),
            "blendermann_delta": p(0.55, "Blendermann 1994 offshore supply vessel (MSS "
                                   "blendermann94.m, vessel 11)", "1"),
            "blendermann_kappa": p(1.2, "Blendermann 1994 offshore supply vessel (MSS "
                                   "blendermann94.m, vessel 11)", "1"),
        },
    }
    with open(OUT, "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")
    print("wrote", os.path.normpath(OUT))

    # --- what the plant loads: its checks and the implied low-frequency model -----------------
    with open(OUT) as f:
        doc = json.load(f)
    m6 = [[doc["rigid_body_mass_MRB"]["value"][i][j]
           + doc["added_mass_infinite_frequency_Ainf"]["value"][i][j] for j in range(6)]
          for i in range(6)]
    print("eig sym(MRB)          ", ["%.4g" % e for e in sym_eigenvalues(symmetric_part(mrb))])
    print("eig sym(MRB + A(inf)) ", ["%.4g" % e for e in sym_eigenvalues(symmetric_part(m6))])
    print("eig sym(D)            ", ["%.4g" % e for e in sym_eigenvalues(symmetric_part(d_lin))])
    print("eig sym(G)            ", ["%.4g" % e for e in sym_eigenvalues(symmetric_part(g_mat))])
    m_lf, d_lf, mem_h = low_frequency_model(doc)
    check(all(close(mem_h[a][b], mem_lf[i][j], 1e-12, 1e-9) for a, i in enumerate(H)
              for b, j in enumerate(H)), "read-back memory added mass")
    print("memory zero-frequency added mass [u v r]:")
    for row in mem_h:
        print("  ", ["%.6g" % x for x in row])
    print("M_lf = MRB + A(inf) + memory, [u v r]:")
    for row in m_lf:
        print("  ", [repr(x) for x in row])
    print("  asymmetry", max(abs(m_lf[a][b] - m_lf[b][a]) for a in range(3) for b in range(3)))
    print("  eigenvalues", ["%.6g" % e for e in sym_eigenvalues(symmetric_part(m_lf))])
    print("D_lf [u v r]:")
    for row in d_lf:
        print("  ", [repr(x) for x in row])
    print("  eigenvalues of (D + D^T)/2", ["%.6g" % e for e in
                                            sym_eigenvalues(symmetric_part(d_lf))])
    print("  time constants M_ii / D_ii [s]", ["%.1f" % (m_lf[k][k] / d_lf[k][k])
                                              for k in range(3)])
    print("X_uu %.6g kg/m, cross-flow C_D %.6g" % (x_uu, cd_2d))


if __name__ == "__main__":
    main()
