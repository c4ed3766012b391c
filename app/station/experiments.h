// The thesis' experiments, one command each (`ebba experiment list`, `ebba experiment run
// NAME`): each plans its runs, has the harness run them (worker processes, resumable), and
// reduces the results to its report: every run with its inputs and results (NAME.json), one
// CSV row per run (NAME.csv), the summary table beside the thesis' figures with one line saying
// whether the thesis' finding holds (NAME.md), and the figure in the thesis' form (NAME.png,
// drawn by the front end from the chart below).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/station/experiment_chart.h"
#include "app/station/experiment_harness.h"

namespace ebba::app {

enum class ExperimentScale { Quick, Full };

struct ExperimentRequest {
  std::string name;
  ExperimentScale scale = ExperimentScale::Quick;
  int seeds = 0;  // 0: the scale's number of repetitions
  int jobs = 1;
  std::string out;                // DIR
  std::string library;            // the knowledge base the configurators draw on
  std::vector<std::string> data;  // regression: numeric CSV data sets, "FILE.csv:INPUTS"
  std::string robot;              // empty: the experiment's
  std::string track;              // empty: the experiment's
  double max_time_s = 0.0;        // simulated seconds per run at most; 0: the experiment's
  bool progress = true;
};

struct ExperimentReport {
  nlohmann::json json;  // NAME.json: {"experiment", "scale", inputs..., "runs": [...], ...}
  std::vector<std::string> csv_header;
  std::vector<std::vector<std::string>> csv_rows;
  std::string markdown;
  ExperimentChart chart;
  std::vector<ExperimentChart> more_panels;  // drawn below `chart` in the same NAME.png
  bool interrupted = false;                  // no report is written then
  size_t failed = 0;  // runs that failed (diverged, an error, a killed worker)
};

class Experiment {
 public:
  virtual ~Experiment() = default;
  virtual const char* name() const = 0;
  virtual const char* section() const = 0;  // where the thesis has it: "5.3.3, fig 5.6"
  virtual const char* summary() const = 0;  // one line for `ebba experiment list`
  virtual bool needsLibrary() const { return true; }
  // Plans and runs the experiment through `harness` and reduces its results. InputError for
  // bad options, naming them.
  virtual ExperimentReport run(const ExperimentRequest& request,
                               ExperimentHarness& harness) const = 0;
};

// Every experiment, in the order `ebba experiment list` shows them.
const std::vector<const Experiment*>& experiments();
// The experiment of that name; InputError naming the known ones if there is none.
const Experiment& findExperiment(const std::string& name);

// The CSV text of a report (RFC 4180 quoting, '.' decimals whatever the locale).
std::string reportCsv(const ExperimentReport& report);

}  // namespace ebba::app
