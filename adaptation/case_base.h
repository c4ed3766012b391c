// CaseBase: the in-memory case-based representation of one knowledge base (thesis 5.1) with the
// similarity-based rating of its cases (5.2, eqs. 5.2-5.6) and the k-NN behavior merge (eq. 5.7).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "adaptation/experience.h"
#include "adaptation/library_config.h"

namespace ebba::adaptation {

struct CaseBaseOptions {
  // Equally sized bins per context feature over its context limits (thesis 5.1: ten; 5.3 uses
  // eleven). Values outside the limits go to the edge bins. 1..65535.
  std::array<int, kContextSize> bins{10, 10, 10, 10};
  // The thesis' `maximum_counter` (5.1): 0 is unlimited. Once a context evaluation's counter
  // reaches it, the counter stays there and every new evaluation enters the running means with
  // weight 1 / max_counter, so older evaluations fade geometrically (factor 1 - 1/max_counter).
  int max_counter = 0;
  // A context evaluation takes part in the rating only with at least this many evaluations
  // (thesis 5.1: "filter out experiences with too few significant"); a case without such a
  // context evaluation is not used. >= 1.
  int min_evaluations = 1;
};

// One state context class of a case (thesis 5.1, Figure 5.2): the binned context, a counter and
// per performance feature the running mean p̄ and mean of squares p²̄.
struct ContextEvaluation {
  std::array<std::uint16_t, kContextSize> bin{};
  std::int32_t case_index = -1;  // the case it belongs to
  std::int32_t next = -1;        // the case's next context evaluation (-1: last)
  std::int32_t counter = 0;      // capped at max_counter (the weight of the running means)
  std::int64_t evaluations = 0;  // all evaluations ever retained (not capped)
  Performance mean{};            // p̄_i; NaN while feature i had no finite value
  Performance mean_sq{};         // p²̄_i
  std::array<std::int32_t, kPerformanceSize> n{};  // finite values per feature (capped)

  // Eq. 5.1: σ²_i = p²̄_i − p̄_i² (clamped at 0 against rounding); NaN without values.
  double variance(int i) const;
  Performance variances() const;
};

// One case per behavior (thesis 5.1: the problem solution) with its context evaluations.
struct Case {
  control::Behavior b;
  std::int32_t first = -1;  // first context evaluation
  std::int32_t contexts = 0;
  std::int64_t evaluations = 0;
};

// One rated case (thesis 5.2): s_c = s_a * s_z of its most similar usable context evaluation.
struct RankedCase {
  std::int32_t case_index = -1;
  std::int32_t evaluation = -1;  // the chosen context evaluation ê (eq. 5.3)
  double s_c = 0.0, s_a = 0.0, s_z = 0.0;
};

// The k-NN merge of eq. 5.7 and the expected performance of the merged behavior.
struct MergedBehavior {
  control::Behavior b;     // only adaptable parameters leave the library's defaults
  Performance expected{};  // s_c-weighted mean of the K chosen context evaluations' p̄
  int k = 0;               // cases merged (<= K)
  double s_c = 0.0;        // of the best case: the estimate that competes between controllers
};

// The context exponent G of s_c = s_a s_z^G (CaseQuery::context_exponent): eq. 5.2's is 1, and
// every place that takes one (command line, library, recipe) accepts [1, 1000].
inline constexpr double kEq52ContextExponent = 1.0;
inline constexpr double kMaxContextExponent = 1000.0;
inline bool validContextExponent(double g) {  // false for NaN
  return g >= kEq52ContextExponent && g <= kMaxContextExponent;
}

// The query of a rating (thesis 5.2): the target values a (commanded and meta targets; NaN for
// features that are not part of the action or not commanded), the state context z, the
// prioritization w and the context weights w_z.
struct CaseQuery {
  Performance a{};
  Context z{};
  Performance w{};
  Context w_z{1.0, 1.0, 1.0, 1.0};
  // s_c = s_a s_z^context_exponent (eq. 5.2 with 1). Eq. 5.4's s_z hardly separates contexts
  // (a case at slope_x -3.5 deg scores 0.97 for a query at -35 deg); an exponent > 1 sharpens it.
  double context_exponent = kEq52ContextExponent;
};

class CaseBase {
 public:
  // An empty case base; `config` gives the context limits (binning, normalization), the
  // performance limits, the behavior defaults and which parameters are adaptable.
  explicit CaseBase(const LibraryConfig& config, const CaseBaseOptions& options = {});
  // Built from the experiences of one knowledge base (Figure 5.3 for each).
  static CaseBase build(const LibraryConfig& config, const std::vector<Experience>& experiences,
                        const CaseBaseOptions& options = {});

  void reserve(std::size_t cases, std::size_t context_evaluations);
  // Retain (Figure 5.3): adds one evaluation to the case of its behavior (a new case if the
  // behavior is new) and to the context evaluation of its binned context (a new one if the
  // case never met that bin); incremental, no rebuild. False (nothing stored) for a behavior or
  // context with a non-finite value.
  bool retain(const Experience& e);

  // The bin of every context feature: floor((z - min) / (max - min) * bins), clamped to
  // [0, bins - 1]; and the center of a bin in feature units (the discretized context z_e).
  std::array<std::uint16_t, kContextSize> binOf(const Context& z) const;
  double binCenter(int feature, int bin) const;
  Context binCenters(const std::array<std::uint16_t, kContextSize>& bin) const;

  // Eq. 5.4 for one context evaluation and eq. 5.6 for a performance vector.
  double contextSimilarity(const CaseQuery& q, const ContextEvaluation& e) const;
  double actionSimilarity(const CaseQuery& q, const Performance& p) const;

  // Rates every usable case (eqs. 5.2-5.6) and returns them sorted by s_c, best first (ties: the
  // case retained first). limit > 0 keeps only the best `limit` (a partial sort). Weights must
  // be finite and >= 0 (InputError otherwise).
  std::vector<RankedCase> rank(const CaseQuery& q, std::size_t limit = 0) const;
  // Eq. 5.7 over the first min(K, ranking.size()) entries; K >= 1. With an empty ranking: the
  // defaults, k = 0. If all their s_c are 0 the K behaviors are averaged with equal weights.
  MergedBehavior merge(const std::vector<RankedCase>& ranking, int K) const;

  std::size_t caseCount() const { return cases_.size(); }
  std::size_t contextEvaluationCount() const { return evals_.size(); }
  std::int64_t experienceCount() const { return experiences_; }
  const Case& at(std::size_t i) const { return cases_[i]; }
  const ContextEvaluation& evaluation(std::int32_t i) const { return evals_[i]; }
  // The case of a behavior, or -1.
  std::int32_t find(const control::Behavior& b) const;
  // True if the context evaluation takes part in the rating (min_evaluations).
  bool usable(const ContextEvaluation& e) const {
    return e.evaluations >= options_.min_evaluations;
  }

  const LibraryConfig& config() const { return config_; }
  const CaseBaseOptions& options() const { return options_; }

 private:
  struct BehaviorHash {
    std::size_t operator()(const control::Behavior& b) const;
  };
  void add(std::int32_t eval, const Performance& p);
  std::uint64_t packedKey(const std::array<std::uint16_t, kContextSize>& bin) const;

  LibraryConfig config_;
  CaseBaseOptions options_;
  std::vector<Case> cases_;
  std::vector<ContextEvaluation> evals_;
  // What the rating scans linearly (structure of arrays, one entry per context evaluation): the
  // packed bins, the case and whether it is usable, so a rank reads little memory.
  std::vector<std::uint64_t> eval_key_;
  std::vector<std::int32_t> eval_case_;
  std::vector<std::uint8_t> eval_usable_;
  std::unordered_map<control::Behavior, std::int32_t, BehaviorHash> index_;
  std::int64_t experiences_ = 0;
};

}  // namespace ebba::adaptation
