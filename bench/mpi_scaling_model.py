#!/usr/bin/env python3
"""Step-time model of a brisance run split over MPI ranks, and what it predicts.

Per step every rank computes its particles, then exchanges its halo (no overlap of the two):

  t_step = t_compute + t_halo + t_reduce
  t_compute = (N / R) * imbalance / (rate_per_core * threads * thread_efficiency)
  t_halo    = sum over neighbours of [2 messages (ghost state, tags) * alpha
                                      + bytes_to_neighbour / beta]   + local packing
  t_reduce  = ceil(log2 R) * alpha        (the displacement-bound max every step)

Ghosts are counted from geometry: the domain (a box, or a cylinder's bounding box with its fill
fraction) is cut into kx * ky * kz near-cubic sub-boxes; a rank holds every particle of another
sub-box whose centre lies within the halo width w = 2 r_max + skin + margin (= 1.7 d with the
defaults) of its own sub-box: face slabs l^2 w, edge prisms l w^2, corner cubes w^3, at the
packing's number density. A ghost costs 13 doubles (position, orientation, velocity, angular
velocity) plus a 4-byte tag per step. brisance's ranks own ranges of a Morton curve, not boxes;
their surfaces are rougher, which --check measures against this count (target: within 2x).

  --check DIR  compares the model with the result.json files of bench/mpi_bench.sh
  (default)    prints strong and weak scaling to 64-1024 ranks on two commodity networks, and
               what the 10^9-particle lab cylinder would need.
Numbers in the defaults are stated where they are used; every one is a command-line option.
"""
import argparse
import glob
import json
import math
import os
import statistics
import sys

FCC_DENSITY = math.sqrt(2.0)  # particles per d^3 in a face-centred cubic lattice of spacing d
BYTES_PER_GHOST_STEP = 13 * 8 + 4
BYTES_PER_PARTICLE = 462 + 226  # state, constants, beams, adjacency; + contact lists if all candidates
NETWORKS = {
    # name: (latency s, bandwidth B/s of one node's link). The ranks of a node share its link;
    # the model sends all halo bytes through it (neighbours on the same node would be faster).
    "infiniband_hdr100": (1.5e-6, 12.0e9),
    "ethernet_25g": (15e-6, 2.8e9),
}
CORES_PER_NODE = 32
# Measured by bench/mpi_bench.sh (final_gather in the 2-rank results): the whole model's bytes per
# particle in the final gather to rank 0, and rank 0's labelling time per particle.
GATHER_BYTES_PER_PARTICLE = 515.0
LABEL_NS_PER_PARTICLE = 150.0
LAYOUTS = {  # name: threads per rank (ranks per node = CORES_PER_NODE / threads)
    "pure MPI, 32 ranks x 1 thread per node": 1,
    "hybrid, 4 ranks x 8 threads per node": 8,
}


def factor3(R, aspect=(1.0, 1.0, 1.0)):
    """kx*ky*kz = R with sub-boxes closest to cubes for a domain of the given aspect ratio."""
    best = None
    for kx in range(1, R + 1):
        if R % kx:
            continue
        for ky in range(1, R // kx + 1):
            if (R // kx) % ky:
                continue
            kz = R // kx // ky
            sides = [aspect[0] / kx, aspect[1] / ky, aspect[2] / kz]
            surface = sides[0] * sides[1] + sides[1] * sides[2] + sides[0] * sides[2]
            if best is None or surface < best[0]:
                best = (surface, (kx, ky, kz))
    return best[1]


def halo(N, R, d, aspect=(1.0, 1.0, 1.0), fill=1.0, width_d=1.7):
    """Mean and largest ghosts per rank, mean neighbours per rank, for N particles of diameter d."""
    density = FCC_DENSITY / d**3 * fill  # particles per unit volume of the bounding box
    volume = N / density
    scale = (volume / (aspect[0] * aspect[1] * aspect[2])) ** (1.0 / 3.0)
    L = [a * scale for a in aspect]
    k = factor3(R, aspect)
    l = [L[i] / k[i] for i in range(3)]
    w = width_d * d
    ghosts, neighbours = [], []
    for ix in range(k[0]):
        for iy in range(k[1]):
            for iz in range(k[2]):
                g, n = 0.0, 0
                for dx in (-1, 0, 1):
                    for dy in (-1, 0, 1):
                        for dz in (-1, 0, 1):
                            if (dx, dy, dz) == (0, 0, 0):
                                continue
                            jx, jy, jz = ix + dx, iy + dy, iz + dz
                            if not (0 <= jx < k[0] and 0 <= jy < k[1] and 0 <= jz < k[2]):
                                continue
                            ext = [l[a] if s == 0 else min(w, l[a]) for a, s in enumerate((dx, dy, dz))]
                            g += ext[0] * ext[1] * ext[2] * density
                            n += 1
                ghosts.append(g)
                neighbours.append(n)
    return statistics.mean(ghosts), max(ghosts), statistics.mean(neighbours), k


def step_time(N, R, args, network, threads=1, n_ghost=None, peers=None):
    alpha, beta_node = NETWORKS[network]
    beta = beta_node / max(1, min(R, CORES_PER_NODE // threads))
    if n_ghost is None:
        n_ghost, _, peers, _ = halo(N, R, args.d, args.aspect, args.fill)
    blocks = math.ceil(N / 4096)
    imbalance = math.ceil(blocks / R) / (blocks / R) if R > 1 else 1.0
    t_compute = (N / R) * imbalance / (args.rate_per_core * threads * (args.thread_efficiency if threads > 1 else 1.0))
    if R == 1:
        return t_compute, 0.0
    bytes_out = n_ghost * BYTES_PER_GHOST_STEP
    t_halo = peers * 2 * alpha + bytes_out / beta + 2 * bytes_out / args.memory_bandwidth
    t_reduce = math.ceil(math.log2(R)) * alpha
    return t_compute + t_halo + t_reduce, t_halo + t_reduce


def scaling_tables(args):
    print(f"assumed: {args.rate_per_core:.3g} particle-steps/s per core (intact lattice, one thread),"
          f" {args.thread_efficiency:g} per-thread efficiency within a rank, d = {args.d * 1e3:g} mm,"
          f" halo width 1.7 d, {BYTES_PER_GHOST_STEP} B per ghost per step, {CORES_PER_NODE} cores per node")
    for network in NETWORKS:
        alpha, beta = NETWORKS[network]
        print(f"\n## {network}: latency {alpha * 1e6:g} us, {beta / 1e9:g} GB/s per node, shared by its ranks")
        for layout, T in LAYOUTS.items():
            print(f"\n### {layout}\n")
            cases = [(cores, args.strong_n) for cores in (64, 128, 256, 512, 1024)]
            table(f"strong scaling, N = {args.strong_n:.3g} particles (cube)", cases, T, args, network)
            cases = [(cores, args.weak_n * cores) for cores in (64, 128, 256, 512, 1024)]
            table(f"weak scaling, {args.weak_n:.3g} particles per core", cases, T, args, network)


def table(title, cases, T, args, network):
    """Step time and efficiency against one core doing the same particles per core."""
    print(f"{title}; efficiency against one core\n")
    print("| cores | ranks | particles | particles/rank | ghosts/rank | neighbours | step ms | comm % | efficiency |")
    print("|---|---|---|---|---|---|---|---|---|")
    for cores, N in cases:
        R = cores // T
        t, c = step_time(N, R, args, network, threads=T)
        g, _, p, _ = halo(N, R, args.d, args.aspect, args.fill)
        t1, _ = step_time(N / cores, 1, args, network)
        print(f"| {cores} | {R} | {N:.3g} | {N / R:.3g} | {g:.3g} | {p:.1f} | {t * 1e3:.3g} |"
              f" {100 * c / t:.1f} | {t1 / t:.2f} |")
    print()


def lab_cylinder(args):
    """The 10^9-particle lab cylinder (diameter 140 mm, length 280 mm, 10 mm hole)."""
    N = 1e9
    D, Lc, hole = 0.140, 0.280, 0.010
    volume = math.pi / 4 * (D * D - hole * hole) * Lc
    fill = volume / (D * D * Lc)  # of the bounding box
    d = (volume * 0.74 / N * 6 / math.pi) ** (1 / 3)  # random dense packing fills ~0.6-0.74
    dt = args.dt_per_d * d
    steps = args.t_end_us * 1e-6 / dt
    print(f"\n## the lab cylinder at 10^9 particles: d = {d * 1e3:.3f} mm, dt = {dt * 1e9:.3g} ns,"
          f" {steps:.3g} steps for {args.t_end_us:g} us")
    print(f"memory: {BYTES_PER_PARTICLE} B/particle -> {N * BYTES_PER_PARTICLE / 2**40:.2f} TiB in total,"
          f" plus the halo copies (below)")
    print("\n| nodes | cores | ranks x threads | GiB per rank | network | step s | hours | comm % |")
    print("|---|---|---|---|---|---|---|---|")
    sub = argparse.Namespace(**vars(args))
    sub.d, sub.aspect, sub.fill = d, (1.0, 1.0, 2.0), fill
    for nodes in (8, 32, 128):
        for T in LAYOUTS.values():
            R = nodes * CORES_PER_NODE // T
            g, gmax, p, _ = halo(N, R, d, sub.aspect, fill)
            mem = (N / R + gmax) * BYTES_PER_PARTICLE / 2**30
            for network in NETWORKS:
                t, c = step_time(N, R, sub, network, threads=T, n_ghost=g, peers=p)
                hours = steps * t / 3600 * args.fracture_slowdown
                print(f"| {nodes} | {nodes * CORES_PER_NODE} | {R} x {T} | {mem:.2f} | {network} | {t:.3g} |"
                      f" {hours:.3g} | {100 * c / t:.1f} |")
    print(f"\n(hours include a x{args.fracture_slowdown:g} slowdown of fracturing steps over intact ones;"
          " the scene build, the Lanczos time step and the final gather are not in them: at this size"
          " they must be done by slab and distributed, see docs/mpi.md)")


def final_analysis(args):
    """The end of a run: fragment labelling, gathered to rank 0 (today) or distributed."""
    print("\n## the final fragment labelling: the whole model gathered to rank 0 (today) against a"
          " distributed labelling")
    print(f"assumed: {args.gather_bytes_per_particle:g} B per particle gathered (particles and their"
          f" beams, measured), {args.label_ns_per_particle:g} ns per particle to label on one core"
          f" (measured), {args.beams_per_particle:g} beams per particle, {args.node_memory_gib:g} GiB per node,"
          f" fragments = {args.fragment_fraction:g} x particles; bytes into rank 0 through its node's link\n")
    print("| particles | ranks x threads | network | gather s | rank 0 labels s | rank 0 needs GiB | fits a node |"
          " distributed: local s | boundary pairs | boundary s | fragment list s | distributed s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    D, Lc, hole = 0.140, 0.280, 0.010
    volume = math.pi / 4 * (D * D - hole * hole) * Lc
    fill = volume / (D * D * Lc)
    for N, label in ((1e8, "cube"), (1e9, "lab cylinder")):
        d = (volume * 0.74 / N * 6 / math.pi) ** (1 / 3) if label == "lab cylinder" else args.d
        aspect = (1.0, 1.0, 2.0) if label == "lab cylinder" else (1.0, 1.0, 1.0)
        f = fill if label == "lab cylinder" else 1.0
        for R, T in ((64, 1), (256, 1), (1024, 1), (128, 8)):
            for network in NETWORKS:
                alpha, beta_node = NETWORKS[network]
                per_node = CORES_PER_NODE // T
                remote = max(0.0, 1 - per_node / R)
                t_gather = N * args.gather_bytes_per_particle * remote / beta_node + R * alpha
                t_label = N * args.label_ns_per_particle * 1e-9
                need = N * (args.gather_bytes_per_particle + 16) / 2**30
                fits = need < args.node_memory_gib * 0.8
                # Distributed: union-find over the rank's own beams, then the rank-crossing beams'
                # (label, label) pairs to rank 0 (16 B each), united there and sent back; then each
                # fragment's (label, particles, volume, mass) to rank 0 for the size distribution.
                t_local = N / R * args.label_ns_per_particle * 1e-9
                g, _, _, _ = halo(N, R, d, aspect, f, width_d=1.0)
                pairs = R * g * args.beams_per_particle / 2
                t_boundary = 2 * (pairs * 16 * remote / beta_node + math.ceil(math.log2(R)) * alpha) + \
                    pairs * args.label_ns_per_particle * 1e-9
                frags = N * args.fragment_fraction
                t_list = frags * 32 * remote / beta_node + frags * 20e-9
                t_dist = t_local + t_boundary + t_list
                print(f"| {N:.0e} {label} | {R} x {T} | {network} | {t_gather:.3g} | {t_label:.3g} | {need:.0f} |"
                      f" {'yes' if fits else 'no'} | {t_local:.3g} | {pairs:.3g} | {t_boundary:.3g} | {t_list:.3g} |"
                      f" {t_dist:.3g} |")
    print("\n(compare with the run's hours above: the gather and labelling are seconds to minutes;"
          " the limit is rank 0's memory, not time)")


def check(args):
    """Measured halo traffic and ghosts (bench/mpi_bench.sh results) against the model's count."""
    rows = []
    for path in sorted(glob.glob(os.path.join(args.check, "*.json"))):
        r = json.load(open(path))
        d = r.get("decomposition")
        if not d or "scene" not in r:
            continue
        job = r["job"]["scene"]
        R = d["count"]
        N = r["scene"]["particles"]
        dd = job["particle_diameter_mm"] * 1e-3
        aspect = tuple(job["size_mm"]) if job["kind"] == "box" else (1.0, 1.0, 1.0)
        fill = r["scene"].get("packing_fraction_global", 0.74) / 0.74
        g_model, _, p_model, k = halo(N, R, dd, aspect, fill)
        g_meas = statistics.mean(d["ghosts_per_rank"])
        b_meas = statistics.mean(d["ghost_bytes_per_step_per_rank"])
        m_meas = statistics.mean(d["ghost_messages_per_step_per_rank"])
        b_model = g_model * BYTES_PER_GHOST_STEP
        rows.append((os.path.basename(path), R, N, k, g_meas, g_model, b_meas, b_model, m_meas, 2 * p_model))
    if not rows:
        print(f"no decomposed results in {args.check}")
        return 1
    print("\n## model check: ghosts and halo traffic per step, measured / model (target within 2x)\n")
    print("| run | ranks | particles | model grid | ghosts/rank measured | model | bytes/step/rank measured | model | ratio | messages/step/rank measured | model |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    worst = 1.0
    for name, R, N, k, gm, gmod, bm, bmod, mm, mmod in rows:
        ratio = bm / bmod
        worst = max(worst, ratio, 1 / ratio)
        print(f"| {name} | {R} | {N} | {k[0]}x{k[1]}x{k[2]} | {gm:.0f} | {gmod:.0f} | {bm:.3g} | {bmod:.3g} | {ratio:.2f} | {mm:.2f} | {mmod:.0f} |")
    print(f"\nlargest factor between measured and modelled bytes per step: {worst:.2f}"
          f" ({'within' if worst <= 2 else 'OUTSIDE'} 2x)")
    return 0 if worst <= 2 else 1


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--check", metavar="DIR", help="compare with bench/mpi_bench.sh results in DIR")
    ap.add_argument("--rate-per-core", type=float, default=4.0e6,
                    help="particle-steps/s of one core, intact lattice (bench/README.md: 4.7e6 at 1 thread)")
    ap.add_argument("--thread-efficiency", type=float, default=0.9, help="per-thread efficiency of a rank's threads")
    ap.add_argument("--memory-bandwidth", type=float, default=5e9, help="B/s a rank packs and unpacks halo buffers at")
    ap.add_argument("--d", type=float, default=1e-4, help="particle diameter, m (scaling tables)")
    ap.add_argument("--strong-n", type=float, default=1e8, help="particles of the strong-scaling case")
    ap.add_argument("--weak-n", type=float, default=1e6, help="particles per rank of the weak-scaling case")
    ap.add_argument("--dt-per-d", type=float, default=7.29e-9 / 1e-4,
                    help="time step per metre of diameter at dt_safety 0.5 (quickstart: 7.29 ns at 0.1 mm)")
    ap.add_argument("--t-end-us", type=float, default=150.0, help="simulated time of the lab cylinder run")
    ap.add_argument("--fracture-slowdown", type=float, default=1.5,
                    help="fracturing step cost over intact (contacts of freed particles)")
    ap.add_argument("--gather-bytes-per-particle", type=float, default=GATHER_BYTES_PER_PARTICLE,
                    help="bytes a particle and its beams take in the final gather (bench/mpi_bench.sh)")
    ap.add_argument("--label-ns-per-particle", type=float, default=LABEL_NS_PER_PARTICLE,
                    help="ns per particle rank 0 takes to label the fragments (bench/mpi_bench.sh)")
    ap.add_argument("--beams-per-particle", type=float, default=6.0, help="intact beams per particle (FCC: 6)")
    ap.add_argument("--node-memory-gib", type=float, default=192.0, help="memory of one node, GiB")
    ap.add_argument("--fragment-fraction", type=float, default=0.05,
                    help="fragments per particle at the end (a heavily fragmented run)")
    args = ap.parse_args()
    args.aspect, args.fill = (1.0, 1.0, 1.0), 1.0
    if args.check:
        return check(args)
    scaling_tables(args)
    lab_cylinder(args)
    final_analysis(args)
    return 0


if __name__ == "__main__":
    sys.exit(main())
