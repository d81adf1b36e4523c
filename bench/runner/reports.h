// summary.csv and pairwise.csv (design §11) from the rows of episodes.csv.
#pragma once

#include <string>
#include <vector>

#include "cambench/runner/episode_table.h"
#include "cambench/runner/statistics.h"

namespace cambench {

// One row per policy, in `policies` order: episodes that ran (n) and failed (n_error); return mean with
// its bootstrap 95 % CI (scenarios resampled, statistics.h), median, IQM with its CI; collision rate with its
// Wilson interval; share meeting every threshold; mean total Pc, dv, |da|; mean decision latency (empty
// without timings).
std::string summary_csv(const std::vector<EpisodeRow>& rows, const std::vector<std::string>& policies,
                        const BootstrapOptions& bootstrap = {});

// For every ordered pair of policies (a != b): the probability that a's return beats b's on the same
// scenario and seed (ties count one half), with its bootstrap 95 % CI; pairs where either failed are
// left out.
std::string pairwise_csv(const std::vector<EpisodeRow>& rows, const std::vector<std::string>& policies,
                         const BootstrapOptions& bootstrap = {});

// A configuration trained with several seeds is one row: policies whose specs differ only in a
// `seed-N` part of a path (`drqn(model=cfg/seed-3/model.json)`) are its models, and the row's label has
// `seed-*` there. Per configuration: models, episodes; mean and IQM return with 95 % intervals of the
// crossed bootstrap over models and scenarios; collision, thresholds-met and no-burn shares; mean dv,
// |da|; the standard deviation across models of their mean returns. Only scenarios every model ran
// enter. Empty (no header) when no configuration has two models or more.
std::string configurations_csv(const std::vector<EpisodeRow>& rows, const std::vector<std::string>& policies,
                               const BootstrapOptions& bootstrap = {});
// The configuration label of a policy spec (`seed-*` for `seed-N`), or the spec itself.
std::string configuration_of(const std::string& policy);

// summary.csv, pairwise.csv and (when it has rows) configurations.csv into `dir`, each atomically.
void write_result_tables(const std::string& dir, const std::vector<EpisodeRow>& rows,
                         const std::vector<std::string>& policies, const BootstrapOptions& bootstrap);

}  // namespace cambench
