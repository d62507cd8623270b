#!/usr/bin/env python3
"""A panel-code cross-check of lashsim's built-in ship response (issue 14).

Capytaine (a linear potential-flow boundary-element code) solves the radiation and
diffraction problems of a box with the paper's ship's length, breadth and displacement:
111.8 x 18.9 m, with the draught that floats 6045 t (2.790 m), and the centre of gravity
placed so that GM is the paper's 2.019 m. The motions are taken about the centre of gravity,
where the roll moment of a long wave is exactly rho*g*V*GM times its slope (docs/ship-motion.md).

It writes, in WAMIT's formats with ULEN = 1 (so the files read as SI per unit wave amplitude):
    assets/capytaine/box.1    added mass and radiation damping: PER I J A/rho B/(rho*omega)
    assets/capytaine/box.3    excitation (Froude-Krylov + diffraction): PER BETA I |X| phase Re Im,
                              X = F / (rho*g*a), i.e. m^2 for forces and m^3 for moments
    assets/capytaine/box.4    motion RAOs: PER BETA I |xi| phase Re Im (m/m, rad/m), with the
                              roll damped at 5 % of critical (the paper ship's assumed ratio),
                              radiation damping alone elsewhere
    assets/capytaine/box.hst  hydrostatic stiffness: I J C/(rho*g)
    assets/capytaine/box.json the box, the mass properties and the Capytaine version
Phases are WAMIT's e^{+i omega t} (Capytaine's e^{-i omega t} results are conjugated).

Regenerate (about a minute on two cores):
    python3 -m venv .venv && .venv/bin/pip install capytaine
    .venv/bin/python tools/capytaine_box.py
src/capytaine.rs reads these files; it does not need Capytaine.
"""

import json
import pathlib

import numpy as np
import xarray as xr
import capytaine as cpt

RHO, G = 1025.0, 9.81
L, B = 111.8, 18.9
DISPLACEMENT_T = 6045.0
GM = 2.019
T = DISPLACEMENT_T * 1e3 / RHO / (L * B)
KB, BM = T / 2.0, B * B / (12.0 * T)
KG = KB + BM - GM
Z_G = KG - T  # above the waterline
# Wavelengths from half the length to three lengths (the lambda/L 0.5 to 3).
LAMBDA_OVER_L = [0.5, 0.6, 0.75, 0.9, 1.0, 1.25, 1.5, 1.75, 2.0, 2.25, 2.5, 2.75, 3.0]
BETAS_DEG = [0.0, 45.0, 90.0, 135.0, 180.0]
DOFS = ["Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw"]
# Pitch and yaw radius of gyration 0.25 L (assumed, typical of a ferry). The roll inertia is
# chosen so that the box rolls at the paper's 10 s with its own added mass at that frequency,
# which makes box.4's roll comparable with lashsim's roll oscillator.
K_YY = 0.25 * L
ROLL_PERIOD_S = 10.0
ROLL_DAMPING_RATIO = 0.05


def main() -> None:
    out = pathlib.Path(__file__).resolve().parent.parent / "assets" / "capytaine"
    out.mkdir(parents=True, exist_ok=True)
    # 2.3 m panels along, 1.9 m across, 0.7 m down: 24 panels per shortest wave (56 m).
    mesh = cpt.mesh_parallelepiped(
        size=(L, B, T), center=(0.0, 0.0, -T / 2.0), resolution=(48, 10, 4), missing_sides={"top"}
    )
    mass = RHO * L * B * T
    cog = (0.0, 0.0, Z_G)
    body = cpt.FloatingBody(mesh=mesh, dofs=cpt.rigid_body_dofs(rotation_center=cog), center_of_mass=cog, mass=mass)
    # The box's exact hydrostatics about G: Capytaine's own, from the panels' centres, miss
    # 1/n^2 of the waterplane's inertia (1 % in roll with 10 panels across).
    volume = L * B * T
    stiffness = np.zeros((6, 6))
    stiffness[2, 2] = RHO * G * L * B
    stiffness[3, 3] = RHO * G * (L * B**3 / 12.0 + volume * (-T / 2.0 - Z_G))
    stiffness[4, 4] = RHO * G * (B * L**3 / 12.0 + volume * (-T / 2.0 - Z_G))
    body.hydrostatic_stiffness = body.add_dofs_labels_to_matrix(stiffness)
    c44 = stiffness[3, 3]
    w_roll = 2.0 * np.pi / ROLL_PERIOD_S
    roll_problem = cpt.RadiationProblem(body=body, omega=w_roll, radiating_dof="Roll", rho=RHO, g=G)
    a44_at_roll = cpt.BEMSolver().solve(roll_problem).added_masses["Roll"]
    i44 = c44 / w_roll**2 - a44_at_roll
    inertia = np.diag([mass, mass, mass, i44, mass * K_YY**2, mass * K_YY**2])
    body.inertia_matrix = body.add_dofs_labels_to_matrix(inertia)

    omegas = np.array([np.sqrt(2.0 * np.pi * G / (r * L)) for r in LAMBDA_OVER_L])
    test_matrix = xr.Dataset(
        coords={
            "omega": omegas,
            "wave_direction": np.radians(BETAS_DEG),
            "radiating_dof": DOFS,
            "rho": RHO,
            "g": G,
            "water_depth": np.inf,
        }
    )
    ds = cpt.BEMSolver().fill_dataset(test_matrix, body)

    c = stiffness
    a44 = ds["added_mass"].sel(radiating_dof="Roll", influenced_dof="Roll").values
    # Roll damping: 5 % of critical at each frequency, on top of the radiation damping.
    b44 = 2.0 * ROLL_DAMPING_RATIO * np.sqrt(c[3, 3] * (inertia[3, 3] + a44))
    dissipation = xr.DataArray(
        np.zeros((len(omegas), 6, 6)),
        coords={"omega": omegas, "radiating_dof": DOFS, "influenced_dof": DOFS},
        dims=["omega", "radiating_dof", "influenced_dof"],
    )
    dissipation.loc[dict(radiating_dof="Roll", influenced_dof="Roll")] = b44
    rao = cpt.post_pro.rao(ds, dissipation=dissipation)

    lines1, lines3, lines4 = [], [], []
    for w in sorted(omegas):
        per = 2.0 * np.pi / w
        for i, di in enumerate(DOFS):
            for j, dj in enumerate(DOFS):
                a = float(ds["added_mass"].sel(omega=w, radiating_dof=di, influenced_dof=dj))
                b = float(ds["radiation_damping"].sel(omega=w, radiating_dof=di, influenced_dof=dj))
                lines1.append(f"{per:.6f} {i + 1} {j + 1} {a / RHO:.8e} {b / (RHO * w):.8e}")
        for beta in BETAS_DEG:
            sel = dict(omega=w, wave_direction=np.radians(beta))
            for i, d in enumerate(DOFS):
                x = np.conj(complex(ds["excitation_force"].sel(**sel, influenced_dof=d))) / (RHO * G)
                lines3.append(row(per, beta, i, x))
                r = np.conj(complex(rao.sel(**sel, radiating_dof=d)))
                lines4.append(row(per, beta, i, r))
    header = "# Capytaine %s, box %.1f x %.1f x %.4f m, G %.4f m above the waterline; tools/capytaine_box.py\n" % (
        cpt.__version__, L, B, T, Z_G
    )
    (out / "box.1").write_text(header + "\n".join(lines1) + "\n")
    (out / "box.3").write_text(header + "\n".join(lines3) + "\n")
    (out / "box.4").write_text(header + "\n".join(lines4) + "\n")
    hst = [f"{i + 1} {j + 1} {c[i, j] / (RHO * G):.8e}" for i in range(6) for j in range(6)]
    (out / "box.hst").write_text(header + "\n".join(hst) + "\n")
    meta = {
        "capytaine": cpt.__version__,
        "rho_kg_m3": RHO,
        "g_m_s2": G,
        "length_m": L,
        "breadth_m": B,
        "draught_m": T,
        "displacement_t": mass / 1e3,
        "gm_m": GM,
        "kg_m": KG,
        "rotation_centre_above_waterline_m": Z_G,
        "radii_of_gyration_m": {"roll": float(np.sqrt(i44 / mass)), "pitch": K_YY, "yaw": K_YY},
        "roll_period_s": ROLL_PERIOD_S,
        "roll_damping_ratio_in_box_4": ROLL_DAMPING_RATIO,
        "panels": int(mesh.nb_faces),
        "lambda_over_l": LAMBDA_OVER_L,
        "wamit_beta_deg": BETAS_DEG,
    }
    (out / "box.json").write_text(json.dumps(meta, indent=2) + "\n")
    print(f"{mesh.nb_faces} panels, {len(omegas)} frequencies, {len(BETAS_DEG)} headings -> {out}")


def row(per: float, beta: float, i: int, x: complex) -> str:
    return f"{per:.6f} {beta:.1f} {i + 1} {abs(x):.8e} {np.degrees(np.angle(x)):.4f} {x.real:.8e} {x.imag:.8e}"


if __name__ == "__main__":
    main()
