#!/usr/bin/env python3
"""The rows of docs/reproduction.md's Table 2 comparison, and the issue's three criteria, from
finished cuts' cut.json files, so that the table is computed, not copied by hand.

    benches/table2_rows.py docs/table2-r1-g1/edge1-p*.json

Each file is one `rockcut cut` case; its penetration and spacing pick the paper's row, read
from tests/data/table2_multi_indentation.csv (the reference transcription). Cases
the paper's table does not have are skipped with a note. Standard library only.
"""
import csv
import json
import os
import sys

TABLE_2 = os.path.join(os.path.dirname(__file__), "..", "tests", "data",
                       "table2_multi_indentation.csv")


def paper_table():
    """Table 2 of the paper as transcribed (tests/data, a copy of
    ../shared/reference/table2_multi_indentation.csv): (p mm, s mm) -> (total energy J/m,
    chip area m², specific energy J/m³), chip and energy None for "minor isolated chipping"."""
    with open(TABLE_2) as f:
        rows = csv.DictReader(line for line in f if not line.startswith("#"))
        return {
            (float(r["penetration_mm"]), 10 * float(r["spacing_cm"])): (
                float(r["total_energy_Nm"]),
                float(r["chip_area_m2"]) if r["chip_area_m2"] else None,
                float(r["specific_energy_Nm_per_m2"]) if r["specific_energy_Nm_per_m2"] else None,
            )
            for r in rows
        }


PAPER_ROWS = paper_table()
# The table prints spacings to 1 mm (6.4 cm for the 63.5 mm): a case takes the row of
# its penetration whose spacing is within this.
SPACING_TOLERANCE_MM = 0.6


def paper_row(case):
    """The paper's (work, chip, SE) for the case's penetration and spacing, or None."""
    p_mm, s_mm = key(case)
    for (p, s), values in PAPER_ROWS.items():
        if p == p_mm and abs(s - s_mm) <= SPACING_TOLERANCE_MM:
            return values
    return None


def key(case):
    """The case's (p mm, s mm)."""
    return round(1e3 * case["penetration_m"], 1), round(1e3 * case["spacing_m"], 1)


def sci(x):
    """1.23e-4 style, the docs' way of writing areas and energies."""
    mantissa, exponent = f"{x:.2e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def grouped(x):
    return f"{round(x):,}"


def row(case):
    p_mm, s_mm = key(case)
    paper_work, paper_chip, paper_se = paper_row(case)
    paper = f"{grouped(paper_work)}, " + (
        f"{sci(paper_chip)}, {sci(paper_se)}" if paper_chip else "groove"
    )
    passes = [q["work_j_per_m"] for q in case["passes"]]
    work = case["total_work_j_per_m"]
    ours = " + ".join(grouped(w) for w in passes) + f" = {grouped(work)}"
    main = case["main_chip_area_m2"]
    chips = case["chip_area_m2"]
    if main:
        neck = case["main_chip_neck_bonds"]
        held = "loose" if neck == 0 else f"a slab ({neck} bond{'s' if neck != 1 else ''})"
        over_main = work / main
        over_all = work / chips

        def ratio(se):
            return f" ({se / paper_se:.2f})" if paper_se else ""

        main_cells = [
            f"{sci(main)}, {held}",
            f"**{sci(over_main)}**{ratio(over_main)}",
            sci(chips),
            f"{sci(over_all)}{ratio(over_all)}",
        ]
    else:
        main_cells = ["groove", "–", sci(chips), "–"]
    cells = [f"{p_mm:g}", f"{s_mm:g}", f"{s_mm / p_mm:.1f}", paper, ours,
             f"{work / paper_work:.2f}"] + main_cells
    return "| " + " | ".join(cells) + " |"


def criteria(cases):
    """The issue's three criteria, per penetration, on both chip measures."""
    lines = []
    for p in sorted({key(c)[0] for c in cases}):
        row_cases = sorted((c for c in cases if key(c)[0] == p), key=lambda c: c["s_over_p"])
        chipped = [c for c in row_cases if c["main_chip_area_m2"]]
        for name, area in (("main chip", "main_chip_area_m2"), ("every chip", "chip_area_m2")):
            if not chipped:
                lines.append(f"p {p:g} mm, {name}: no case formed a main chip")
                continue
            best = min(chipped, key=lambda c: c["total_work_j_per_m"] / c[area])
            within = all(
                0.5 <= c["total_work_j_per_m"] / c[area] / paper_row(c)[2] <= 2.0
                for c in chipped if paper_row(c)[2])
            lines.append(
                f"p {p:g} mm, {name}: minimum at s/p {best['s_over_p']:.1f} "
                f"({'in' if 8 <= best['s_over_p'] <= 12 else 'outside'} 8–12); "
                f"{'all' if within else 'not all'} within a factor 2 of the paper's")
        widest = row_cases[-1]
        lines.append(f"p {p:g} mm: widest spacing s/p {widest['s_over_p']:.1f} "
                     f"{'a groove' if not widest['main_chip_area_m2'] else 'a main chip'} "
                     f"({len({key(c) for c in row_cases})} of 4 spacings run)")
    return lines


def main(paths):
    cases = []
    for path in paths:
        with open(path) as f:
            case = json.load(f)
        p_mm, s_mm = key(case)
        if paper_row(case) is None:
            print(f"skipped {path}: p {p_mm} mm, s {s_mm} mm is not in Table 2",
                  file=sys.stderr)
            continue
        cases.append(case)
    cases.sort(key=lambda c: (c["penetration_m"], c["spacing_m"]))
    print("| p (mm) | s (mm) | s/p | paper: work, chip, SE | ours: work, pass 1 + 2 | "
          "work ours / paper | main chip (held by) | work / main chip (× paper) | "
          "every chip | work / every chip (× paper) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for case in cases:
        print(row(case))
    print()
    for line in criteria(cases):
        print(line)


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
