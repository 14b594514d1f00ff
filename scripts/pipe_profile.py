"""The radius profile r(x) of a run's pipe, from its config.resolved.yaml: the table if it
has one, else the base radius with its raised-cosine narrowings (docs/model.md section 3).
Geometry for drawing the wall; the scripts compute nothing else of the model."""
import math


def radius_profile(pipe):
    """r(x) in m of the resolved config's `pipe` map."""
    table = pipe.get("table") or []
    if table:
        xs, rs = [row[0] for row in table], [row[1] for row in table]

        def r_table(x):
            if x <= xs[0]:
                return rs[0]
            for (x0, r0), (x1, r1) in zip(zip(xs, rs), zip(xs[1:], rs[1:])):
                if x <= x1:
                    return r0 + (r1 - r0) * (x - x0) / (x1 - x0)
            return rs[-1]
        return r_table

    def r_narrowed(x):
        r = pipe["radius_m"]
        for n in pipe.get("narrowings") or []:
            a, length = n["start_m"], n["length_m"]
            if a <= x <= a + length:
                r += (n["min_radius_m"] - pipe["radius_m"]) * (1 - math.cos(2 * math.pi * (x - a) / length)) / 2
        return r
    return r_narrowed
