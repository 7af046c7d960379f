"""Render the benchmark records (``benchmarks/results/*.json``) as Markdown, one table per benchmark.

    python benchmarks/render.py            # rewrites benchmarks/results/README.md
    python benchmarks/render.py --check    # exit 1 if README.md is not what the records give

Each row of a table is one row of one record, led by the record's date and commit; below the
table, each record's machine, software and exact command. A record gives its rows as ``table``
or, for the scripts' own JSON layouts, the rows are derived here from what it holds (the suite's
``summary``, ``bench_step.py --json`` output under ``data``, ...). The test suite checks that the
committed README.md is up to date (``tests/unit/test_benchmark_records.py``).
"""

from __future__ import annotations

import argparse
import statistics
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import record

OUT = record.RESULTS / "README.md"

Row = dict[str, Any]

#: benchmark -> (title, one paragraph on what it measures and how to read it, columns)
BENCHMARKS: dict[str, tuple[str, str, list[tuple[str, str]]]] = {
    "outlet_reflection": (
        "Pressure pulse at an outlet (`outlet_reflection.py`)",
        "A right-going pulse in a channel from an inlet to an outlet: the peak that comes back to "
        "the probe section over the incident peak (less the run without the pulse), for the "
        "frozen (do-nothing) and the hybrid (non-reflecting) outlet; the run's mass balance.",
        [
            ("treatment", "outlet"),
            ("scheme", "scheme"),
            ("dx", "dx"),
            ("c0", "c0"),
            ("incident", "incident peak"),
            ("reflected", "reflected peak"),
            ("ratio", "reflected / incident"),
            ("mass_in", "mass in"),
            ("mass_out", "mass out"),
            ("mass_held", "mass held"),
            ("imbalance", "imbalance"),
        ],
    ),
    "dam_break_3d": (
        "SPHERIC Test 2 probes against PySPH and the experiment (`dam_break_3d.py`)",
        "Impact time T (= t sqrt(g/H)) when p* = p/(rho g H) first reaches 0.5 and the peak p* "
        "within 0.5 after it, at the probes P1 and P3 on the obstacle's face, one definition for "
        "every row; the water front x (m) near the floor before impact. edacsph with the case's "
        "options (WCSPH with PySPH's alpha = 0.25), PySPH's `dam_break_3d` (WCSPH) at the same "
        "dx, the experiment of Kleefsman et al. (2005); one thread each.",
        [
            ("code", "code"),
            ("nx", "nx"),
            ("dx", "dx (m)"),
            ("P1_T_impact", "P1 impact T"),
            ("P1_peak", "P1 peak p*"),
            ("P3_T_impact", "P3 impact T"),
            ("P3_peak", "P3 peak p*"),
            ("front_t0.2", "front t=0.2 s"),
            ("front_t0.4", "front t=0.4 s"),
            ("wall_s", "wall s"),
        ],
    ),
    "cylinder": (
        "Flow past a cylinder (`cylinder.py`)",
        "The `cylinder` case: recirculation length L_r (in D, from the rear of the cylinder) at "
        "the end of the run, its error against the unconfined reference 0.93 D at Re = 20, its "
        "spread and mean over the last five samples (steadiness; one sample is noisy at these "
        "nx), blockage D/H uncorrected, the inlet and outlet planes' distances from the centre "
        "(read from the command line in records from before they were columns); drag and lift coefficients of the named body `cylinder` "
        "(F / (rho U^2 D / 2)) over the second half of the run: mean drag and its pressure and "
        "viscous parts, half the lift's range, sqrt(2) times its RMS (a sinusoid's amplitude) "
        "and the amplitude of the sinusoid at the shedding frequency fitted to it (least "
        "squares: particle noise left out), Strouhal number from the peak of the lift's spectrum "
        "(from its zero crossings in records without the RMS column); kick: the duration of the "
        "start-up rotation that breaks the wake's symmetry (D/U; 0: none).",
        [
            ("scheme", "scheme"),
            ("re", "Re"),
            ("nx", "nx (across D)"),
            ("blockage", "D/H"),
            ("upstream", "inlet (D upstream)"),
            ("downstream", "outlet (D downstream)"),
            ("kick", "kick (D/U)"),
            ("t", "t (D/U)"),
            ("recirculation", "L_r / D"),
            ("recirculation_err", "error vs 0.93"),
            ("recirculation_spread", "spread"),
            ("recirculation_mean", "mean of last 5"),
            ("cd_mean", "C_d (mean)"),
            ("cd_ref", "C_d ref"),
            ("cd_p", "C_d pressure"),
            ("cd_v", "C_d viscous"),
            ("cl_amp", "C_l amplitude"),
            ("cl_amp_rms", "C_l amplitude (RMS)"),
            ("cl_amp_fit", "C_l amplitude (fit)"),
            ("strouhal", "St"),
            ("imbalance", "mass imbalance"),
            ("wall_s", "wall time (s)"),
        ],
    ),
    "speed_accuracy": (
        "Speed and accuracy against PySPH (`suite.py`)",
        "Each case, scheme and resolution run by edacsph and by PySPH's matching example at the "
        "same settings, alternately. Throughput is fluid particles x steps per second of the time "
        "loop; the ratio is edacsph's over PySPH's (median of neighbouring pairs; in brackets from "
        "CPU time). Error ratio: edacsph's error over PySPH's at the same nx, by the case's own "
        "measure (below 1: edacsph more accurate).",
        [
            ("case", "case"),
            ("t", "t"),
            ("scheme", "edacsph scheme"),
            ("peer", "PySPH run"),
            ("nx", "nx"),
            ("n", "fluid N"),
            ("threads", "threads"),
            ("pairs", "pairs"),
            ("edacsph_mps", "edacsph M p-steps/s"),
            ("pysph_mps", "PySPH M p-steps/s"),
            ("ratio", "throughput ratio"),
            ("ratio_cpu", "(CPU)"),
            ("ratio_pairs", "pair ratios"),
            ("metric", "error"),
            ("error_edacsph", "edacsph"),
            ("error_pysph", "PySPH"),
            ("error_ratio", "error ratio"),
        ],
    ),
    "frontier": (
        "Where edac-c pays for itself (`frontier.py`)",
        "From suite records: per case and run, the CPU time of the time loop (on a shared machine "
        "the wall time measures the load as much as the run), the case's lead error and the "
        "kinetic-energy error. For each edac-c run, the CPU time edac-tv would need for the same "
        "error by a power law through its two runs nearest in error (interpolated between them, "
        "extrapolated beyond), and whether edac-c is cheaper there.",
        [
            ("case", "case"),
            ("t", "t"),
            ("scheme", "scheme"),
            ("nx", "nx"),
            ("n", "fluid N"),
            ("steps", "steps"),
            ("cpu", "CPU s"),
            ("wall", "wall s"),
            ("metric", "error"),
            ("error", "value"),
            ("ke", "KE error"),
            ("tv_cpu_same_error", "edac-tv CPU s at that error"),
            ("how", "how"),
            ("edac_c_cheaper", "edac-c cheaper"),
        ],
    ),
    "edac_c_convergence": (
        "Where edac-c's Taylor-Green error comes from (`edac_c_convergence.py`)",
        "Taylor-Green (Re = 100 where no Re is given) from the lattice, one start per row, or from "
        "starts jiggled by 1e-9 dx (seed given); ensemble rows: mean and range over those seeds. "
        "run rows: L1 of |u|, decay of max |u|, "
        "kinetic-energy error (and signed), amplitude along the exact mode less 1 (+ : too little "
        "decay), particle migration along the pressure-mode shape. budget rows: rate of the "
        "amplitude over the steps after t, by source, in % of the exact decay rate (exact: -100).",
        [
            ("kind", "kind"),
            ("variant", "variant"),
            ("re", "Re"),
            ("nx", "nx"),
            ("seed", "seed"),
            ("seeds", "seeds"),
            ("t", "t"),
            ("l1", "L1 |u|"),
            ("l1_range", "range"),
            ("decay", "decay"),
            ("decay_range", "range"),
            ("ke_signed", "KE err (signed)"),
            ("ke_signed_range", "range"),
            ("amp", "amplitude - 1"),
            ("migration", "migration"),
            ("p_l1", "p L1"),
            ("viscous", "viscous %|b|"),
            ("pressure", "pressure %|b|"),
            ("kinematic", "kinematic %|b|"),
            ("shift", "shift %|b|"),
            ("total_less_exact", "total - exact %|b|"),
            ("status", "status"),
            ("cpu_s", "CPU s"),
        ],
    ),
    "wall_ghost": (
        "Walls: Adami's ghost velocity and the linear one (`wall_ghost.py`)",
        "The channels (4 wall layers, 1 thread) against their series solutions at tf: largest and "
        "RMS |u - u_exact| / U over the fluid, the largest |v| / U, and the order of the largest "
        "error over the next coarser nx.",
        [
            ("case", "case"),
            ("scheme", "scheme"),
            ("ghost_velocity", "ghost velocity"),
            ("nx", "nx"),
            ("tf", "t"),
            ("linf", "max error"),
            ("order", "order"),
            ("l2", "RMS error"),
            ("vmax", "max |v|"),
            ("cpu_s", "CPU s"),
            ("wall_s", "wall s"),
        ],
    ),
    "preprint_nu": (
        "EDAC's pressure diffusivity: alpha h c0/8 or the preprint's nu (`preprint_nu.py`)",
        "Taylor-Green Re = 100 to a short time (plain EDAC breaks down later): mean over starts "
        "jiggled by 1e-9 dx of L1 of |u|, decay of max |u| (time mean) and the kinetic-energy "
        "error at tf. Dam break (the case's EDAC options): front error against Koshizuka & Oka "
        "and the largest fluid |p| over rho0 g H up to tf.",
        [
            ("case", "case"),
            ("variant", "variant"),
            ("nx", "nx"),
            ("tf", "t"),
            ("l1_end", "L1 |u|"),
            ("decay_mean", "decay (mean)"),
            ("ke_end", "KE error"),
            ("front_error_t0.2", "front err t=0.2"),
            ("front_error_t0.4", "t=0.4"),
            ("front_error_t0.6", "t=0.6"),
            ("p_max", "max |p|/(rho0 g H)"),
            ("status", "status"),
            ("wall_s", "wall s"),
        ],
    ),
    "tv_terms": (
        "EDAC-TV with and without the corrected transport-velocity terms (`tv_terms.py`)",
        "Taylor-Green Re = 100: mean over starts jiggled by 1e-9 dx, [range]; L1 of |u|, decay "
        "of max |u| (time mean) and kinetic-energy error at tf. Cavity Re = 100: Ghia errors of "
        "the centreline profiles averaged over the last five outputs 0.5 apart (relative to U). "
        "Poiseuille, Couette: max |u - u_exact| / U at each nx and the observed order.",
        [
            ("case", "case"),
            ("variant", "variant"),
            ("nx", "nx"),
            ("tf", "t"),
            ("seeds", "seeds"),
            ("l1_end", "L1 |u|"),
            ("l1_end_range", "range"),
            ("l1_mean", "L1 |u| (time mean)"),
            ("l1_mean_range", "range"),
            ("decay_mean", "decay (mean)"),
            ("ke_end", "KE error"),
            ("ke_end_range", "range"),
            ("rms", "cavity rms"),
            ("max", "cavity max"),
            ("linf", "channel max err / U per nx"),
            ("order", "order"),
            ("wall_s", "wall s"),
        ],
    ),
    "cavity_windows": (
        "Cavity score over averaging windows (`cavity_windows.py`)",
        "Lid-driven cavity, Re = 100, one run per code and variant to the last window's end, "
        "scored against Ghia et al. (RMS over U) on centreline profiles averaged over the five "
        "outputs 0.5 apart that end at each t. edacsph with its carried rates at 16 bits (the "
        "default), 24 bits and float64: round-off variants of one method. The spread of the score "
        "between windows and variants is how far a single window's ratio can be trusted.",
        [
            ("scheme", "scheme"),
            ("nx", "nx"),
            ("code", "code"),
            ("rates", "carried rates"),
            ("windows", "RMS per window (t = ...)"),
            ("mean", "mean RMS"),
            ("ratio", "x PySPH"),
            ("spread", "max spread / U"),
            ("wall_s", "wall s"),
        ],
    ),
    "cavity_ghia": (
        "Lid-driven cavity against Ghia et al. (`docs/make_cavity_figures.py`)",
        "|SPH - Ghia| / U at the tabulated interior points of the centrelines, the profiles "
        "averaged over the last five snapshots; spread: the largest change of u or v over those "
        "snapshots, over U (how steady the flow still is). One thread per run.",
        [
            ("re", "Re"),
            ("nx", "nx"),
            ("tf", "t"),
            ("scheme", "scheme"),
            ("options", "options"),
            ("u_max", "u max"),
            ("u_rms", "u RMS"),
            ("v_max", "v max"),
            ("v_rms", "v RMS"),
            ("max", "max"),
            ("rms", "RMS"),
            ("spread", "spread"),
            ("wall_s", "wall s"),
        ],
    ),
    "dam_break_walls": (
        "Dam-break walls at impacts (`dam_break_walls.py`)",
        "2D dam break (EDAC journal form) to t = 2.5 unless said, per wall variant: clip = "
        "wall_pushes_only, none = neither clipping nor impact terms, impedance / mirror / impact "
        "= the acoustic wall pressure / mirrored divergence / both (no clipping); -noav: no "
        "artificial viscosity. Penetration: the deepest fluid particle centre past a wall "
        "surface over the run, in dx; through: particles beyond the wall layers (PySPH: the "
        "most at once). Front Z/W at T = t sqrt(2g/W) = 1, 1.5, 2, 2.5 beside the experiments "
        "and PySPH's EDAC dam break; p peak: the right wall's pressure at y = 0.2 H over rho0 g H "
        "(largest sample, every 0.005 s); dt ratio: the smallest ratio over the run of "
        "min(0.25 h/(c0 + |u|max), 0.25 sqrt(h/|a|max)) to the fixed step; a variant run "
        "with adaptive-dt takes that step where it is the shorter, and its least step over the "
        "fixed one is dt min.",
        [
            ("code", "code"),
            ("nx", "nx"),
            ("variant", "variant"),
            ("status", "status"),
            ("t", "t end"),
            ("penetration_dx", "penetration/dx"),
            ("through", "through"),
            ("Z@T1", "Z at T=1"),
            ("Z@T1.5", "T=1.5"),
            ("Z@T2", "T=2"),
            ("Z@T2.5", "T=2.5"),
            ("p_peak", "p peak"),
            ("dt_ratio", "dt ratio"),
            ("dt_min_ratio", "dt min"),
            ("wall_s", "wall s"),
        ],
    ),
    "stability_map": (
        "Stability map (`stability_map.py`)",
        "Every scheme on every case at hard settings, indicators at the end of the run (or the "
        "last good step): p noise (RMS of p minus its Shepard-smoothed value, over rho0 U^2), "
        "the smallest particle distance over dx, the fraction of particles with under half the "
        "lattice's neighbours (initial value in brackets), Taylor-Green's energy drift against "
        "the exact decay, kinetic energy max over initial (cavity: over the lid's). Flags: "
        "clumping (min distance < 0.3 dx), voids (void fraction up by > 0.1), p noise (> 0.1), "
        "flow lost (drift > 0.5). Figure: `docs/figures/stability_map.png`.",
        [
            ("run", "run"),
            ("scheme", "scheme"),
            ("status", "status"),
            ("flags", "flags"),
            ("p_noise", "p noise"),
            ("min_dist", "min dist/dx"),
            ("void_frac", "void frac"),
            ("void_frac0", "(initial)"),
            ("energy_drift", "energy drift"),
            ("ke_ratio", "KE ratio"),
            ("t_end", "t end"),
            ("wall_s", "wall s"),
            ("detail", "detail"),
        ],
    ),
    "snapshot_size": (
        "Snapshot and memory size (`snapshot_size.py`)",
        "Bytes per particle (walls included), mid-run: of a checkpoint (the full float64 state a "
        "restart reads) and of the default output snapshot (float32 fields, for viewing); of the "
        "same state written as `--fields u,v,p --float32`; and of the particle columns in memory. "
        "Records from before checkpoints give the restartable snapshot of their version as "
        "snapshot B/p.",
        [
            ("case", "case"),
            ("nx", "nx"),
            ("t", "t"),
            ("scheme", "scheme"),
            ("particles", "particles"),
            ("checkpoint_B_per_particle", "checkpoint B/p"),
            ("output_B_per_particle", "output B/p"),
            ("snapshot_B_per_particle", "snapshot B/p"),
            ("view_B_per_particle", "u,v,p float32 B/p"),
            ("memory_B_per_particle", "memory B/p"),
        ],
    ),
    "hash_runs": (
        "Bitwise hashes of every scheme variant across a change (`hash_runs.py`)",
        "Short runs of each scheme and option set, hashed over every property, before and after a "
        "change of the core, in the default build (FMA contraction on) and with "
        "`-DEDACSPH_FP_CONTRACT=off` (every result rounded as the source is written).",
        [
            ("run", "run"),
            ("fp_contract_fast", "default build"),
            ("fp_contract_off", "fp-contract=off"),
            ("fast_before", "hash before"),
            ("fast_after", "hash after"),
        ],
    ),
    "wait_policy": (
        "Waiting threads: 1 and 2 threads, spinning and sleeping (`wait_policy.py`)",
        "Taylor-Green, edac-tv: particle-steps per second (millions) per OpenMP wait policy, each "
        "configuration in its own process; `default` is a user's start, OMP_WAIT_POLICY unset "
        "(import edacsph then chooses); `SPIN=N` is GOMP_SPINCOUNT=N (spin N rounds, then sleep); "
        "busy processes: busy-looping processes run meanwhile (a shared machine).",
        [
            ("nx", "nx"),
            ("threads", "threads"),
            ("wait_policy", "wait policy"),
            ("load", "busy processes"),
            ("median_Mps", "median M/s"),
            ("min_Mps", "min"),
            ("max_Mps", "max"),
        ],
    ),
    "impact_speed": (
        "Cost of the impact wall terms in the EDAC rates (`impact_speed.py`)",
        "Seconds per `edac_rates` call with the impact wall terms (wall_impedance = wall_mirror = "
        "1) off and on, with and without artificial viscosity (alpha 0.1), on one state of the "
        "dam break (h = 1.3 dx) and of Taylor-Green (no walls: fluid rows only); the four "
        "variants interleaved in one process, the ratio on/off as the median (range) over the "
        "rounds; the same for the viscosity on/off. Stage `step`: whole steps of four simulations "
        "of the dam break, alternated by blocks. `build`: the build timed, each in its own run.",
        [
            ("build", "build"),
            ("stage", "stage"),
            ("case", "case"),
            ("form", "form"),
            ("particles", "particles"),
            ("term", "term on/off"),
            ("other", "with"),
            ("off_us", "off us"),
            ("on_us", "on us"),
            ("ratio", "on/off"),
            ("ratio_min", "min"),
            ("ratio_max", "max"),
        ],
    ),
    "guard_cost": (
        "Cost of the blow-up guard (`guard_cost.py`)",
        "The bounds check run after every step (its scan and kinetic-energy sum) against a step.",
        [
            ("scheme", "scheme"),
            ("particles", "particles"),
            ("threads", "threads"),
            ("check_us", "check us"),
            ("scan_us", "scan us"),
            ("kinetic_energy_us", "kinetic energy us"),
            ("step_ms", "step ms"),
            ("share_percent", "share %"),
        ],
    ),
    "memory_estimate": (
        "Memory estimate against peak resident memory (`memory_estimate.py`)",
        "The estimate a run is refused by (`edacsph/_memory.py`) against the measured peak RSS of "
        "the run's process.",
        [
            ("case", "case"),
            ("scheme", "scheme"),
            ("nx", "nx"),
            ("particles", "particles"),
            ("measured_MiB", "measured MiB"),
            ("estimate_MiB", "estimate MiB"),
            ("measured_B_per_particle", "measured B/p"),
            ("estimate_B_per_particle", "estimate B/p"),
            ("ratio", "estimate/measured"),
        ],
    ),
    "rate_bits": (
        "Carried-rate precision (`rate_bits.py`)",
        "Taylor-Green, an ensemble of runs whose lattices differ by a 1e-9 dx jiggle (the flow "
        "amplifies round-off, so single runs cannot tell precisions apart), with the carried rates "
        "in float64, float32 (24 bits) and 16 significant bits: the L1 speed error averaged over "
        "time, mean over the ensemble and its range. Precisions that do not differ beyond the "
        "range are equally accurate.",
        [
            ("scheme", "scheme"),
            ("nx", "nx"),
            ("tf", "t"),
            ("runs", "runs"),
            ("rates", "carried rates"),
            ("l1_speed_mean", "L1 speed error, mean"),
            ("l1_speed_range", "range"),
        ],
    ),
    "bench_step": (
        "Step throughput (`bench_step.py`)",
        "Taylor-Green, edac-tv, quintic kernel, h = dx: wall time of a step per particle, median "
        "of timed blocks, 1 and then 2 threads in one process.",
        [
            ("n", "N"),
            ("threads", "threads"),
            ("ns_per_particle_step", "ns / particle-step"),
            ("mps", "M p-steps/s"),
            ("speedup", "speed-up over 1 thread"),
        ],
    ),
    "bench_step_versus": (
        "Throughput against PySPH (`bench_step.py --versus`)",
        "Taylor-Green: edacsph's edac-tv against PySPH's `--scheme edac --openmp`, same thread "
        "count, alternately in fresh processes; each code's time loop only (start-up, set-up and "
        "code generation excluded). Million particle-steps per second (medians over the rounds) "
        "and edacsph's over PySPH's per round: median (min-max). edacsph threads: those its "
        "steps ran on, as `Simulation.run()` takes them (one below `serial_below()` particles; "
        "blank in records from before that switch); edacsph waiters: how its waiting threads "
        "waited (`wait_policy()`; blank before that choice: they slept).",
        [
            ("n", "N"),
            ("threads", "threads"),
            ("edacsph_threads_used", "edacsph threads"),
            ("edacsph_wait_policy", "edacsph waiters"),
            ("rounds", "rounds"),
            ("edacsph_mps", "edacsph M p-steps/s"),
            ("pysph_mps", "PySPH M p-steps/s"),
            ("ratio", "ratio"),
        ],
    ),
    "bench_step_baseline": (
        "This build against another, side by side (`bench_step.py --baseline`)",
        "Seconds per step of this build over the other build's (below 1: this one is faster), "
        "each round one process of each, order alternated; median and range over the rounds.",
        [
            ("scheme", "scheme"),
            ("case", "case"),
            ("n", "N"),
            ("threads", "threads"),
            ("ratio", "time ratio"),
            ("range", "range"),
            ("baseline", "other build"),
        ],
    ),
    "roofline": (
        "Roofline of a step (`roofline.py`)",
        "Taylor-Green, edac-tv: each stage timed alone, its flops and bytes per particle-step "
        "counted from the code (bytes: each column streamed once, gathers from cache), against "
        "the peak flop rate of the CPU and the measured copy/scale bandwidth (the record holds "
        "both). The bound: the roof (compute or memory) under which the stage's intensity "
        "puts it, and the share of that roof it reaches.",
        [
            ("n", "N"),
            ("threads", "threads"),
            ("stage", "stage"),
            ("ns_per_pstep", "ns/p-step"),
            ("share", "share of step"),
            ("flop_per_pstep", "flop/p-step"),
            ("bytes_per_pstep", "B/p-step"),
            ("intensity", "flop/B"),
            ("gflops", "GFLOP/s"),
            ("gbs", "GB/s"),
            ("bound", "bound"),
        ],
    ),
    "bench_step_scaling": (
        "Two-thread speed-up (`bench_step.py --scaling`)",
        "Taylor-Green, edac-tv: 1-thread over 2-thread step time, each thread count in a fresh "
        "process, medians over rounds (quartiles in brackets). Controls from the same rounds: "
        "`tv_rates` alone (a loop with no serial part), two concurrent 1-thread processes over "
        "one (what the host gives two independent jobs), PySPH's own Taylor-Green EDAC on 1 and "
        "2 threads; CPU time of 2 threads over 1 for the same steps; the share of CPU time the "
        "hypervisor took during the 2-thread runs (steal). On a shared host the rounds scatter: "
        "read the step's figure against its controls.",
        [
            ("n", "N"),
            ("rounds", "rounds"),
            ("work", "p-steps per block"),
            ("step", "step"),
            ("tv_rates", "`tv_rates` alone"),
            ("two_processes", "two processes"),
            ("pysph", "PySPH's step"),
            ("cpu_ratio", "CPU time 2T/1T"),
            ("steal", "steal (2T, median)"),
        ],
    ),
    "bench_step_overhead": (
        "Python's share of a step (`bench_step.py --overhead`)",
        "Taylor-Green, edac-tv: the wall time of `Simulation.run()` outside the core's calls "
        "(each call timed through a forwarding proxy, whose own cost counts as outside), and an "
        "upper bound: run() on an 8 x 8 box, where the C++ work is next to nothing, over run() at "
        "the size (on 2 threads it also counts each OpenMP region's fork and join).",
        [("n", "N"), ("threads", "threads"), ("share", "Python's share"), ("bound", "bound")],
    ),
    "speed_3d": (
        "3D step throughput and memory against PySPH (`speed_3d.py`)",
        "SPHERIC Test 2 dam break, WCSPH, Wendland C2 at h = 1.3 dx, alpha = 0.25, one thread, "
        "same dx: time of a step as the difference of a long and a short run; bytes per "
        "particle as the peak resident size over that of a tiny run. Particles include the "
        "walls (edacsph: 3 layers and a solid obstacle; PySPH's example: 1 layer). Rows with "
        "steps ran to a time (`--tf`): the long run's steps and edacsph's list builds in them "
        "(a skin keeps the lists over several steps). 16-bit list: the fluid-fluid list in the "
        "narrow form (blank in records from before it).",
        [
            ("code", "code"),
            ("dx", "dx"),
            ("particles", "particles"),
            ("fluid", "fluid"),
            ("steps", "steps"),
            ("list_builds", "list builds"),
            ("s_per_step", "s / step"),
            ("ns_per_particle_step", "ns / particle-step"),
            ("ns_per_fluid_step", "ns / fluid-particle-step"),
            ("bytes_per_particle", "B / particle"),
            ("narrow_list", "16-bit list"),
        ],
    ),
    "build_and_tests": (
        "Build and test-suite time",
        "Wall time of a fresh `pip install .` into an empty virtual environment (dependencies "
        "downloaded, the C++ module compiled) and of the default test suite (`pytest`).",
        [("what", "what"), ("wall_s", "wall s"), ("note", "note")],
    ),
    "bodies_checks": (
        "Forces on walls and bodies (`bodies_checks.py`)",
        "Hydrostatic tank (edac, mean over t in [1.5, 2]): the bottom's vertical force over the "
        "fluid's weight and the side walls' thrust over rho g H^2/2, each minus 1; the floating "
        "box of examples/floating_box.py at t = 20 (draft against Archimedes, its error in units "
        "of dx, the fluid's force over the box's weight minus 1, its velocity); the step time "
        "with forces "
        "recorded every step over without (interleaved runs, median and range of the ratios).",
        [
            ("check", "check"),
            ("nx", "nx"),
            ("bottom_over_weight_minus_1", "bottom/weight - 1"),
            ("side_thrust_over_exact_minus_1", "side thrust/exact - 1"),
            ("draft", "draft"),
            ("archimedes", "Archimedes"),
            ("draft_error_over_dx", "draft error / dx"),
            ("force_over_weight_minus_1", "force/weight - 1"),
            ("box_velocity", "box velocity"),
            ("ratio_forces_every_step", "step time ratio"),
            ("ratio_min", "min"),
            ("ratio_max", "max"),
        ],
    ),
}


def _quartiles(v: list[float]) -> str:
    if not v:
        return ""
    if len(v) < 3:
        return f"{statistics.median(v):.2f}"
    q = statistics.quantiles(v, n=4)
    return f"{statistics.median(v):.2f} ({q[0]:.2f}-{q[2]:.2f})"


def _suite_rows(rec: dict[str, Any]) -> list[Row]:
    rows = []
    for s in rec.get("summary", []):
        e, p = s.get("edacsph", {}), s.get("pysph") or {}
        m = s.get("metric")
        tf = next((r.get("tf") for r in rec.get("runs", []) if r.get("case") == s["case"]), None)
        rows.append(
            dict(
                case=s["case"],
                t=tf,
                scheme=s["scheme"],
                peer=p.get("peer"),
                nx=s["nx"],
                n=e.get("n_fluid"),
                threads=rec.get("meta", {}).get("threads"),
                pairs=min(e.get("ok") or 0, p.get("ok") or 0) or None,
                edacsph_mps=_scaled(e.get("particle_steps_per_second"), 1e-6),
                pysph_mps=_scaled(p.get("particle_steps_per_second"), 1e-6),
                ratio=s.get("throughput_ratio"),
                ratio_cpu=s.get("throughput_ratio_cpu"),
                metric=m,
                error_edacsph=e.get("errors", {}).get(m),
                error_pysph=p.get("errors", {}).get(m),
                error_ratio=(s.get("error_ratio") or {}).get(m),
            )
        )
    return rows


def _scaled(v: float | None, k: float) -> float | None:
    return None if v is None else v * k


def _windows_rows(rec: dict[str, Any]) -> list[Row]:
    runs = rec.get("runs", [])
    rows = []
    for r in runs:
        row: Row = dict(scheme=r["scheme"], nx=r["nx"], code=r["code"], rates=r.get("rates"))
        if r.get("status") != "ok":
            row["windows"] = f"{r.get('status')}: {r.get('message', '')}"
            rows.append(row)
            continue
        rms = [r["windows"][k]["rms"] for k in r["windows"]]
        peer = next(
            (
                q
                for q in runs
                if q["code"] == "pysph"
                and q["scheme"] == r["scheme"]
                and q["nx"] == r["nx"]
                and q.get("status") == "ok"
            ),
            None,
        )
        mean = statistics.mean(rms)
        row.update(
            windows=", ".join(
                f"{k.rstrip('0').rstrip('.') if '.' in k else k}: {v:.5f}"
                for k, v in zip(r["windows"], rms, strict=True)
            ),
            mean=round(mean, 5),
            ratio=(mean / statistics.mean(w["rms"] for w in peer["windows"].values()))
            if peer is not None and peer is not r
            else None,
            spread=max(w["spread"] for w in r["windows"].values()),
            wall_s=round(r["wall"]) if r.get("wall") is not None else None,
        )
        rows.append(row)
    order = {"pysph": 0, "edacsph": 1}
    return sorted(rows, key=lambda x: (x["scheme"], x["nx"], order[x["code"]], x["rates"] or ""))


def _bench_step_rows(rec: dict[str, Any]) -> list[Row]:
    data = rec.get("data", {})
    rows = []
    base: dict[int, float] = {}
    for r in data.get("rows", []):
        if r["threads"] == 1:
            base[r["nx"]] = r["seconds_per_step"]
    for r in data.get("rows", []):
        b = base.get(r["nx"])
        rows.append(
            dict(
                n=r["n"],
                threads=r["threads"],
                ns_per_particle_step=r["ns_per_particle_step"],
                mps=r["mparticle_steps_per_s"],
                speedup=b / r["seconds_per_step"] if b and r["threads"] != 1 else None,
            )
        )
    return rows


def _baseline_rows(rec: dict[str, Any]) -> list[Row]:
    data = rec.get("data", {})
    rows = []
    for r in data.get("comparison", []):
        rows.append(
            dict(
                scheme=r["scheme"],
                case=r.get("case"),
                n=r["n"],
                threads=r.get("threads"),
                ratio=r["ratio_median"],
                range=f"{min(r['ratios']):.3f}-{max(r['ratios']):.3f}",
                baseline=data.get("baseline"),
            )
        )
    return rows


def _versus_rows(rec: dict[str, Any]) -> list[Row]:
    rows = []
    for r in rec.get("data", {}).get("versus", []):
        row = {k: r.get(k) for k, _ in BENCHMARKS["bench_step_versus"][2]}
        row["ratio"] = f"{r['ratio']:.2f} ({r['ratio_min']:.2f}-{r['ratio_max']:.2f})"
        rows.append(row)
    return rows


def _overhead_rows(rec: dict[str, Any]) -> list[Row]:
    return [
        dict(
            n=r["n"],
            threads=r["threads"],
            share=f"{100 * r['outside_core']:.1f} %",
            bound=f"{100 * r['bound']:.1f} %",
        )
        for r in rec.get("data", {}).get("overhead", [])
    ]


def _scaling_rows(rec: dict[str, Any]) -> list[Row]:
    rows = []
    for r in rec.get("data", {}).get("scaling", []):
        rows.append(
            dict(
                n=r["n"],
                rounds=r.get("rounds"),
                step=_quartiles(r["step_speedup"]),
                tv_rates=f"{statistics.median(r['tv_rates_speedup']):.2f}",
                two_processes=f"{statistics.median(r['two_process_throughput']):.2f}",
                pysph=_quartiles(r.get("pysph_step_speedup", [])) or None,
                cpu_ratio=statistics.median(r["cpu_time_ratio"])
                if r.get("cpu_time_ratio")
                else None,
                steal=f"{100 * statistics.median(r['steal_two_threads']):.2f} %"
                if r.get("steal_two_threads")
                else None,
            )
        )
    return rows


def _snapshot_rows(rec: dict[str, Any]) -> list[Row]:
    return [
        {k: r.get(k) for k, _ in BENCHMARKS["snapshot_size"][2]}
        for r in rec.get("data", rec.get("rows", []))
    ]


def _stability_rows(rec: dict[str, Any]) -> list[Row]:
    return list(rec.get("rows", []))


#: how rows are found in a record that has no ``table``
DERIVE: dict[str, Callable[[dict[str, Any]], list[Row]]] = {
    "speed_accuracy": _suite_rows,
    "cavity_windows": _windows_rows,
    "bench_step": _bench_step_rows,
    "bench_step_scaling": _scaling_rows,
    "bench_step_versus": _versus_rows,
    "bench_step_baseline": _baseline_rows,
    "bench_step_overhead": _overhead_rows,
    "snapshot_size": _snapshot_rows,
    "stability_map": _stability_rows,
}


#: columns a script's rows gained later, read from an older record's command line: benchmark ->
#: {column: (option, the script's default for it)}
FROM_COMMAND: dict[str, dict[str, tuple[str, float]]] = {
    "cylinder": {
        "upstream": ("--upstream", 5.0),
        "downstream": ("--downstream", 10.0),
        "kick": ("--kick", 0.0),
    },
}


def _from_command(rec: dict[str, Any], rows: list[Row]) -> list[Row]:
    spec = FROM_COMMAND.get(rec["benchmark"])
    if not spec:
        return rows
    words = str(rec.get("command", "")).split()
    for col, (opt, default) in spec.items():
        value = float(words[words.index(opt) + 1]) if opt in words[:-1] else default
        for r in rows:
            r.setdefault(col, value)
    return rows


def _cylinder_drag_parts(rec: dict[str, Any], rows: list[Row]) -> list[Row]:
    """The drag's pressure and viscous parts of a record from before they were columns: means
    over the second half of its own force series (the case's rho0 = U = D = 1, which the
    benchmark does not change)."""
    f = rec.get("forces") or {}
    if not all(k in f for k in ("t", "cylinder_fpx", "cylinder_fvx")) or not f["t"]:
        return rows
    t = f["t"]
    half = [k for k, tk in enumerate(t) if tk >= t[0] + 0.5 * (t[-1] - t[0])]
    for col, key in (("cd_p", "cylinder_fpx"), ("cd_v", "cylinder_fvx")):
        value = sum(f[key][k] for k in half) / len(half) / 0.5
        for r in rows:
            r.setdefault(col, value)
    return rows


#: columns computed from a record's own series where its table lacks them
FILL: dict[str, Callable[[dict[str, Any], list[Row]], list[Row]]] = {
    "cylinder": _cylinder_drag_parts,
}


def rows_of(rec: dict[str, Any]) -> list[Row]:
    """The table rows of one record."""
    if "table" in rec:
        rows = _from_command(rec, [dict(r) for r in rec["table"]])
        fill = FILL.get(rec["benchmark"])
        return fill(rec, rows) if fill else rows
    derive = DERIVE.get(rec["benchmark"])
    if derive is None:
        raise ValueError(f"{rec.get('_file')}: no 'table' and no way to derive one")
    return derive(rec)


def cell(v: Any) -> str:
    """A value as a table cell: floats to 3 significant digits (whole from 1000), None empty."""
    if v is None:
        return ""
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float) and abs(v) >= 1000:
        v = round(v)
    if isinstance(v, float):
        return f"{v:.3g}"
    if isinstance(v, int):
        return f"{v:,}" if abs(v) >= 10000 else str(v)
    return str(v).replace("|", "/").replace("\n", " ")


def _machine(m: dict[str, Any]) -> str:
    mem = f", {m['memory_gb']:g} GB" if m.get("memory_gb") else ""
    return f"{m.get('cpu')}, {m.get('cores')} cores{mem}, {m.get('os')}"


def _software(s: dict[str, Any]) -> str:
    return ", ".join(f"{k} {v}" for k, v in s.items() if v is not None)


def render(records: list[dict[str, Any]]) -> str:
    """The Markdown of every record: one section and one table per benchmark."""
    by: dict[str, list[dict[str, Any]]] = {}
    for rec in records:
        by.setdefault(rec["benchmark"], []).append(rec)
    unknown = sorted(set(by) - set(BENCHMARKS))
    if unknown:
        raise ValueError(f"records of unknown benchmarks {unknown}: add them to render.BENCHMARKS")
    out = [
        "# Benchmark results",
        "",
        "Generated by `python benchmarks/render.py` from the records in this directory (one JSON "
        "file per run: date, machine, commit, command, software, figures); do not edit by hand. "
        "How to run each benchmark: [../README.md](../README.md). Each table's rows lead with the "
        "date (UTC) and commit of the run; the records below it give the machine and the exact "
        "command.",
        "",
    ]
    for name, (title, what, columns) in BENCHMARKS.items():
        recs = by.get(name)
        if not recs:
            continue
        table = [(i, r) for i, rec in enumerate(recs, 1) for r in rows_of(rec)]
        keys = [k for k, _ in columns if any(r.get(k) is not None for _, r in table)]
        extra = [k for _, r in table for k in r if k not in dict(columns)]
        keys += list(dict.fromkeys(extra))
        heads = dict(columns)
        out += [f"## {title}", "", what, ""]
        out.append("| record | date | commit | " + " | ".join(heads.get(k, k) for k in keys) + " |")
        out.append("|---" * (len(keys) + 3) + "|")
        for i, r in table:
            rec = recs[i - 1]
            lead = [str(i), rec["date"][:10], f"`{rec.get('commit') or '?'}`"]
            out.append("| " + " | ".join(lead + [cell(r.get(k)) for k in keys]) + " |")
        out += ["", "Records:", ""]
        for i, rec in enumerate(recs, 1):
            line = (
                f"{i}. [{rec['_file']}]({rec['_file']}), {rec['date']}, commit "
                f"`{rec.get('commit') or '?'}`; {_machine(rec.get('machine', {}))}; "
                f"{_software(rec.get('software', {}))}"
            )
            if rec.get("conditions"):
                line += f"; {rec['conditions']}"
            out.append(line)
            if rec.get("source"):
                out.append(f"   Source: {rec['source']}")
            out.append(f"   `{rec['command']}`")
        out.append("")
    return "\n".join(out)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--check", action="store_true", help="only check README.md is up to date")
    ap.add_argument("--dir", default=str(record.RESULTS), help="the records' directory")
    args = ap.parse_args(argv)
    directory = Path(args.dir)
    text = render(record.load_all(directory))
    dest = directory / "README.md"
    if args.check:
        if not dest.is_file() or dest.read_text() != text:
            print(f"{dest} is out of date: run python benchmarks/render.py", file=sys.stderr)
            return 1
        return 0
    dest.write_text(text)
    print(f"wrote {dest}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
