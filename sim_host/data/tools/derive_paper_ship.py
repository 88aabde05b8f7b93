#!/usr/bin/env python3
"""Derives the default 6-DOF vessel file for the paper's 76.2 m ship (Wang et al. 2016).

Method (every number in the output names its source):
  * Froude scaling of the MSS ShipX supply vessel (Lpp 82.8 m) with lambda = 76.2 / 82.8:
    length ~ lambda, time ~ lambda^0.5, frequency ~ lambda^-0.5; a 6x6 entry (i, j) with
    t_i = 0 for a translation and 1 for a rotation scales as
      inertia / added mass  lambda^(3 + t_i + t_j)
      linear damping        lambda^(2.5 + t_i + t_j)
      restoring             lambda^(2 + t_i + t_j)
    force RAO (per m of wave amplitude) lambda^(2 + t_i); drift coefficient (per m^2) lambda^(1 + t_i).
    Fluid memory K(s) = Cr (sI - Ar)^-1 Br + Dr becomes K'(s) = k_ij K(s lambda^0.5), i.e.
    Ar' = Ar / sqrt(lambda), Br' = Br, Cr' = k_ij Cr / sqrt(lambda), Dr' = k_ij Dr with k_ij the
    damping factor.
  * Rigid-body mass from the paper's Table 2 data set (northern_clipper_3dof.json, 4.591e6 kg);
    CG on the centreline at x = 0 (Table 2's M is diagonal, so its origin is the CG), z_g from
    ShipX scaled; inertia from the ShipX radii of gyration scaled by lambda.
  * Horizontal plane (surge, sway, yaw): the low-frequency inertia M_RB + A_inf + K'(0)' (the
    memory's zero-frequency added mass, -Cr Ar^-2 Br) equals Table 2's M, so A_inf on that block
    is derived as M_Table2 - M_RB - K'(0)'; linear damping on that block is Table 2's D.
  * Heave, roll, pitch: A_inf Froude-scaled and symmetrised ((A + A^T) / 2, potential theory);
    restoring: heave Froude-scaled, roll m g GM_T' and pitch scaled by the displacement ratio so
    the hydrostatics agree with the Table 2 mass; roll viscous damping Froude-scaled ShipX Bv44.
  * Quadratic damping: surge ITTC-1957 friction, sway/yaw cross-flow drag (Fossen 2021 Sec. 6.4).

Run from the repository root:  python3 sim_host/data/tools/derive_paper_ship.py
"""
import json
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
SHIPX = os.path.join(HERE, "..", "vessels", "mss_supply_shipx.json")
TABLE2 = os.path.join(HERE, "..", "..", "..", "firmware", "config", "vessels",
                      "paper_ship_76m", "control_model.json")
OUT = os.path.join(HERE, "..", "vessels", "paper_ship_76m_6dof.json")

L_PAPER = 76.2
ROT = [0, 0, 0, 1, 1, 1]  # 0 = translation, 1 = rotation (surge..yaw)
H = [0, 1, 5]             # horizontal DOFs (0-based) that must match Table 2


def solve(a, b):
    n = len(a)
    m = [list(a[i]) + [b[i]] for i in range(n)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(m[r][c]))
        m[c], m[p] = m[p], m[c]
        for r in range(n):
            if r != c:
                f = m[r][c] / m[c][c]
                m[r] = [m[r][k] - f * m[c][k] for k in range(n + 1)]
    return [m[i][n] / m[i][i] for i in range(n)]


def flat(v):
    return [x[0] if isinstance(x, list) else x for x in v]


def fluid_memory(ss, lam):
    """ShipX fluid-memory pairs Froude-scaled by lam (see the module docstring) and the matrix of
    their zero-frequency added masses -Cr Ar^-2 Br; ShipX's empty placeholder pairs (Ar = 0,
    Cr = 0) are dropped. Shared with derive_mss_supply.py (lam = 1: unchanged values)."""
    sq = math.sqrt(lam)
    memory = []
    mem_lf = [[0.0] * 6 for _ in range(6)]
    for fm in ss["fluid_memory"]:
        i, j = fm["i"] - 1, fm["j"] - 1
        cr = flat(fm["Cr"])
        if all(c == 0.0 for c in cr):
            continue
        k = lam ** (2.5 + ROT[i] + ROT[j])  # damping factor
        ar = [[x / sq for x in row] for row in fm["Ar"]]
        br = flat(fm["Br"])
        cr = [k * c / sq for c in cr]
        dr = [k * x for x in flat(fm["Dr"])]
        y = solve(ar, br)
        z = solve(ar, y)
        mem_lf[i][j] = -sum(c * zz for c, zz in zip(cr, z))
        memory.append({"i": i + 1, "j": j + 1, "Ar": ar, "Br": br, "Cr": cr, "Dr": dr[0]})
    return memory, mem_lf


def wave_tables(sx, lam):
    """Zero-speed ShipX force RAO amplitude and phase and drift coefficients, [dof][freq][heading],
    Froude-scaled by lam. Shared with derive_mss_supply.py (lam = 1: unchanged values)."""
    nf = len(sx["forceRAO"]["w"])
    nh = len(sx["headings"])
    rao_amp = [[[sx["forceRAO"]["amp"][i][k][h][0] * lam ** (2 + ROT[i]) for h in range(nh)]
                for k in range(nf)] for i in range(6)]
    rao_phase = [[[sx["forceRAO"]["phase"][i][k][h][0] for h in range(nh)] for k in range(nf)]
                 for i in range(6)]
    drift = [[[sx["driftfrc"]["amp"][i][k][h][0] * lam ** (1 + ROT[i]) for h in range(nh)]
              for k in range(nf)] for i in range(6)]
    return rao_amp, rao_phase, drift


def main():
    with open(SHIPX) as f:
        sx = json.load(f)
    with open(TABLE2) as f:
        t2 = json.load(f)
    lam = L_PAPER / sx["main"]["Lpp"]
    sq = math.sqrt(lam)
    ss = sx["state_space"]

    def inertia_k(i, j):
        return lam ** (3 + ROT[i] + ROT[j])

    def damping_k(i, j):
        return lam ** (2.5 + ROT[i] + ROT[j])

    def restoring_k(i, j):
        return lam ** (2 + ROT[i] + ROT[j])

    memory, mem_lf = fluid_memory(ss, lam)

    m = t2["mass_kg"]
    zg = ss["r_g"][2] * lam
    k44, k55, k66 = (sx["main"][k] * lam for k in ("k44", "k55", "k66"))
    ig = [m * k44 ** 2, m * k55 ** 2, m * k66 ** 2]
    # M_RB about the CO on the waterline above the CG, r_g = [0, 0, z_g] (Fossen 2021 eq. 3.44)
    mrb = [[0.0] * 6 for _ in range(6)]
    for a in range(3):
        mrb[a][a] = m
    mrb[0][4] = m * zg
    mrb[4][0] = m * zg
    mrb[1][3] = -m * zg
    mrb[3][1] = -m * zg
    mrb[3][3] = ig[0] + m * zg ** 2
    mrb[4][4] = ig[1] + m * zg ** 2
    mrb[5][5] = ig[2]

    ainf_sx = ss["MA_infinite_frequency"]
    ainf = [[0.5 * (ainf_sx[i][j] + ainf_sx[j][i]) * inertia_k(i, j) for j in range(6)]
            for i in range(6)]
    m_t2 = t2["M"]
    for a, i in enumerate(H):
        for b, j in enumerate(H):
            ainf[i][j] = m_t2[a][b] - mrb[i][j] - mem_lf[i][j]

    d_lin = [[0.0] * 6 for _ in range(6)]
    for a, i in enumerate(H):
        for b, j in enumerate(H):
            d_lin[i][j] = t2["D"][a][b]
    d_lin[3][3] = sx["Bv_viscous_damping"][3][3][0] * damping_k(3, 3)

    c_sx = ss["G"]
    disp_ratio = m / (sx["main"]["m"] * lam ** 3)
    g_mat = [[c_sx[i][j] * restoring_k(i, j) for j in range(6)] for i in range(6)]
    g = sx["main"]["g"]
    g_mat[3][3] = m * g * sx["main"]["GM_T"] * lam
    g_mat[4][4] *= disp_ratio

    # ITTC-1957 friction at 2 m/s with form factor 1.1: X_|u|u = 0.5 rho S (1 + k) C_F
    rho = sx["main"]["rho"]
    wetted = sx["main"]["S"] * lam ** 2
    re = 2.0 * L_PAPER / 1.19e-6
    cf = 0.075 / (math.log10(re) - 2.0) ** 2
    x_uu = 0.5 * rho * wetted * 1.1 * cf

    rao_amp, rao_phase, drift = wave_tables(sx, lam)

    froude = ("Froude-scaled (lambda = 76.2 / 82.8 = %.5f) from MSS ShipX supply vessel "
              "(mss_supply_shipx.json); see sim_host/data/tools/derive_paper_ship.py" % lam)
    t2src = "Table 2 of the paper / Fossen and Strand 1999 (northern_clipper_3dof.json)"

    def p(value, source, unit=None):
        o = {"value": value, "source": source}
        if unit:
            o["unit"] = unit
        return o

    out = {
        "format": "dp-plant vessel 1",
        "name": "Paper ship (Wang et al. 2016), 76.2 m offshore supply vessel, 6-DOF unified model",
        "derivation": __doc__.strip(),
        "conventions": "Body axes at the CO: on the centreline, at the waterline, above the CG; "
                       "x forward, y starboard, z down. DOF order surge, sway, heave, roll, pitch, "
                       "yaw. Matrices row-major [i][j]. Memory pairs (i, j) are 1-based: mu_i += "
                       "Cr x + Dr nu_j, x' = Ar x + Br nu_j. Wave tables: headings = wave "
                       "propagation direction relative to the bow, 0 following sea, pi head sea, "
                       "positive towards starboard (MSS convention), zero forward speed.",
        "froude_scale_factor": p(lam, "76.2 m (paper Lpp) / 82.8 m (ShipX Lpp)", "1"),
        "length_m": p(L_PAPER, "paper, Sec. 5 / Table 2 data set", "m"),
        "beam_m": p(t2["seed_particulars"]["beam_m"], "paper particulars (northern_clipper_3dof.json)", "m"),
        "draught_m": p(t2["seed_particulars"]["draught_m"], "paper particulars (northern_clipper_3dof.json)", "m"),
        "water_density_kg_m3": p(rho, "ShipX main.rho", "kg/m^3"),
        "gravity_m_s2": p(g, "ShipX main.g", "m/s^2"),
        "mass_kg": p(m, t2src, "kg"),
        "rigid_body_mass_MRB": p(mrb, "Fossen 2021 eq. 3.44 with mass %s, r_g = [0, 0, %.4f] m "
                                 "(ShipX z_g scaled; x_g = 0 as Table 2's M is diagonal), radii "
                                 "of gyration ShipX k44, k55, k66 scaled by lambda" % (t2src, zg),
                                 "kg, kg m, kg m^2"),
        "added_mass_infinite_frequency_Ainf": p(ainf, "surge/sway/yaw block: Table 2 M - MRB - "
                                                "memory zero-frequency added mass; other entries "
                                                + froude + ", symmetrised",
                                                "kg, kg m, kg m^2"),
        "linear_damping_D": p(d_lin, "surge/sway/yaw block: " + t2src + "; roll: ShipX Bv44 "
                              "(viscous roll damping) " + froude + "; heave/pitch: potential "
                              "damping only (fluid memory)", "kg/s, kg m/s, kg m^2/s"),
        "restoring_G": p(g_mat, "heave/heave-pitch: " + froude + "; roll: m g GM_T with ShipX "
                         "GM_T scaled; pitch: Froude-scaled C55 times the displacement ratio "
                         "%.4f (Table 2 mass / scaled ShipX mass)" % disp_ratio,
                         "N/m, N, N m/rad"),
        "quadratic_damping": {
            "surge_Xuu_kg_m": p(x_uu, "ITTC-1957 friction 0.5 rho S (1+k) C_F, S = ShipX S "
                                "scaled (%.0f m^2), k = 0.1, C_F at 2 m/s (Re %.3g)" % (wetted, re),
                                "kg/m"),
            "cross_flow_drag_coefficient": p(0.8, "Hoerner 2-D cross-flow drag at B/(2T) = 1.5, "
                                             "read from Hoerner's curve as reproduced in Fossen 2021 Sec. 6.4 (approximate)", "1"),
            "cross_flow_strips": p(20, "strip count for the cross-flow integral over the length "
                                   "(Fossen 2021 Sec. 6.4, MSS crossFlowDrag.m)", "1"),
        },
        "fluid_memory": p(memory, froude + "; ShipX placeholder pairs (1,3), (1,5), (3,1), (5,1) "
                          "with Ar = 0, Cr = 0 omitted", "Ar 1/s, Cr damping units"),
        "wave_force_rao": {
            "frequencies_rad_s": p([w / sq for w in sx["forceRAO"]["w"]], froude, "rad/s"),
            "headings_rad": p(sx["headings"], "ShipX headings (unchanged by scaling)", "rad"),
            "amplitude": p(rao_amp, froude + ", zero-speed column", "N/m, N m/m"),
            "phase_rad": p(rao_phase, "ShipX forceRAO.phase, zero speed", "rad"),
        },
        "wave_drift": {
            "frequencies_rad_s": p([w / sq for w in sx["driftfrc"]["w"]], froude, "rad/s"),
            "headings_rad": p(sx["headings"], "ShipX headings", "rad"),
            "coefficients": p(drift, froude + ", zero-speed column; mean force = sum of "
                              "coefficient times amplitude^2", "N/m^2, N m/m^2"),
        },
        "wind": {
            "frontal_area_m2": p(round(18.8 * 9.0, 1), "beam 18.8 m x 9.0 m mean height of "
                                 "superstructure and hull above water (estimate for a 76 m PSV; "
                                 "MSS supply-vessel examples use similar ratios)", "m^2"),
            "lateral_area_m2": p(round(76.2 * 6.0, 1), "length 76.2 m x 6.0 m mean height "
                                 "above water (forecastle, bridge, open aft deck; estimate)", "m^2"),
            "lateral_centroid_height_m": p(5.0, "height of the lateral area's centroid above "
                                           "the waterline (estimate, bridge forward)", "m"),
            "lateral_centroid_x_m": p(8.0, "centroid of the lateral area ahead of the CO "
                                      "(forward superstructure, estimate)", "m"),
            "length_overall_m": p(80.0, "LOA slightly above Lpp 76.2 m (estimate)", "m"),
            "air_density_kg_m3": p(1.224, "MSS blendermann94.m, air at 20 C", "kg/m^3"),
            "blendermann_CD_t": p(0.90, "Blendermann 1994 offshore supply vessel (MSS)", "1"),
            "blendermann_CD_l_AF_bow": p(0.55, "Blendermann 1994 offshore supply vessel (MSS)", "1"),
            "blendermann_CD_l_AF_stern": p(0.80, "Blendermann 1994 offshore supply vessel (MSS)", "1"),
            "blendermann_delta": p(0.55, "Blendermann 1994 offshore supply vessel (MSS)", "1"),
            "blendermann_kappa": p(1.2, "Blendermann 1994 offshore supply vessel (MSS)", "1"),
        },
    }
    with open(OUT, "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")
    print("wrote", OUT, "lambda", lam)
    for i in range(6):
        print(["%.4g" % ainf[i][j] for j in range(6)])
    print("memory LF", [["%.3g" % mem_lf[i][j] for j in range(6)] for i in H])


if __name__ == "__main__":
    main()
