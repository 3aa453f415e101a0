"""How a run's hop statistics depend on the hop definition: the hops of `<stem>.hops.csv`
filtered by a least height of the centre above the resting level (in D), a least height of the
grain's bottom above the bed's top layer (in D; seen from the side, a grain clear of the bed)
and a least duration (s); mean height, length and velocity of what is left, in D and sqrt(R g D).

    python3 docs/hop_sensitivity.py RUN.hops.csv [D=5e-4] [R=1.65]
"""
import csv
import math
import sys


def main():
    path = sys.argv[1]
    d = float(sys.argv[2]) if len(sys.argv) > 2 else 5e-4
    r = float(sys.argv[3]) if len(sys.argv) > 3 else 1.65
    scale = math.sqrt(r * 9.81 * d)
    with open(path) as f:
        hops = [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]
    print(f"{path}: {len(hops)} hops")
    print("| least centre rise [D] | least bottom clearance [D] | least duration [s] | hops | Hs/D | Ls/D | Up/sqrt(RgD) |")
    print("|---|---|---|---|---|---|---|")
    for rise, clear, dur in [(0, None, 0), (0.5, None, 0), (1.0, None, 0), (0, 0.0, 0), (0, 0.5, 0), (0, None, 0.02)]:
        kept = [h for h in hops
                if h["height_centroid_m"] >= rise * d
                and (clear is None or h["height_bottom_m"] >= clear * d)
                and h["duration_s"] >= dur]
        if len(kept) < 2:
            continue
        n = len(kept)
        mean = lambda key, s: sum(h[key] for h in kept) / n / s
        print(f"| {rise} | {'–' if clear is None else clear} | {dur} | {n} | {mean('height_centroid_m', d):.3f} | "
              f"{mean('length_m', d):.2f} | {mean('mean_velocity_m_s', scale):.3f} |")


if __name__ == "__main__":
    main()
