"""The DRQN study's measures of a policy against noop on the same episodes, and its aim
(docs/drqn.md): an episode is harmless when noop meets every threshold in it, so that a burn there is
needless. Shared by drqn_ablation.py and reproduce_study.py."""


def rates(episodes, keys, harmless):
    """Rates over the episodes at `keys` of each table in `episodes` (read_episodes' {(scenario, seed):
    fields} of one or several models): collisions, thresholds met and mean dv over all of them, and
    the share with a burn among the harmless ones ("" when none is harmless)."""
    rows = [e[k] for e in episodes for k in keys]
    calm = [e[k] for e in episodes for k in keys if k in harmless]
    n = len(rows)
    return {
        "n": n,
        "collision_rate": sum(r["collision"] for r in rows) / n,
        "harmless_episodes": len(calm),
        "harmless_burn_rate": sum(r["n_burns"] > 0 for r in calm) / len(calm) if calm else "",
        "thresholds_met_rate": sum(r["thresholds_met"] for r in rows) / n,
        "dv_mean_mps": sum(r["dv_mps"] for r in rows) / n,
    }


def meets_aim(row, threshold_collisions):
    """Collisions at most threshold's, burns in at most 25 % of the harmless episodes, every threshold
    met in at least 80 % of the episodes, mean dv at most 1 m/s."""
    return (row["collision_rate"] <= threshold_collisions and row["harmless_burn_rate"] != "" and
            row["harmless_burn_rate"] <= 0.25 and row["thresholds_met_rate"] >= 0.8 and
            row["dv_mean_mps"] <= 1.0)
