// ScoreBoard: the operator's live scores on the current track (thesis 5.3.1 metrics: position
// accuracy, efficiency, stability, failures, completion, overall), the final report when the
// track is done, and the table of past runs.
#pragma once

#include <QString>
#include <QStringList>
#include <QWidget>
#include <array>
#include <vector>

class QLabel;
class QPushButton;
class QProgressBar;
class QGroupBox;
class QTableWidget;
class QTextBrowser;

namespace ebba::widgets {

// Scores as fractions 0..1 (shown as percentages); failures is a count (tip-overs, belly
// contacts). overall is given, not computed here (thesis: the mean of the criteria).
struct ScoreValues {
  double accuracy = 0.0;
  double efficiency = 0.0;
  double stability = 0.0;
  double completed = 0.0;
  double overall = 0.0;
  int failures = 0;
};

// The scores of a run when it had covered s_m of its path (fractions 0..1, as ScoreValues).
struct RunTraceSample {
  double s_m = 0.0, t_s = 0.0;  // path covered, time since the run's start
  double accuracy = 0.0, efficiency = 0.0, stability = 0.0, overall = 0.0;
  int failures = 0;
};

// One row of the past runs, as the station stores them.
struct RunRecord {
  QString date;  // e.g. ISO 8601
  QString operator_name;
  QString mode;  // manual, case-based, model-based
  QString track;
  ScoreValues scores;
  double duration_s = 0.0;
  std::vector<RunTraceSample> trace;  // s_m ascending; empty for runs stored without one
};

class RunComparePlot;

class ScoreBoard : public QWidget {
  Q_OBJECT
 public:
  enum class Score { Accuracy = 0, Efficiency, Stability, Completed, Overall };

  explicit ScoreBoard(QWidget* parent = nullptr);

  void setScores(const ScoreValues& scores);
  const ScoreValues& scores() const { return scores_; }
  void setOperatorName(const QString& name);
  // The track is done: shows the report of this run (ranked among the past runs).
  void showFinalReport(const RunRecord& run);
  // Back to the live scores (also the report's "Close" button).
  void showLive();
  bool isShowingReport() const;
  void setPastRuns(const std::vector<RunRecord>& runs);
  // The past runs selected in the table (indices into setPastRuns' list, table order).
  std::vector<int> selectedRuns() const;
  // Two runs' score traces in one plot, instead of the live scores; `leads` has one line per
  // score (RunComparePlot::Score order) saying how B fared against A, computed by the caller.
  void showComparison(int a, int b, const QStringList& leads);
  bool isShowingComparison() const;
  RunComparePlot* comparePlot() const { return compare_; }
  QPushButton* compareButton() const { return compare_button_; }

  QProgressBar* bar(Score s) const { return bars_[static_cast<int>(s)]; }
  QLabel* failuresLabel() const { return failures_; }
  QTableWidget* pastRunsTable() const { return table_; }
  QTextBrowser* reportView() const { return report_; }

 signals:
  void reportClosed();
  // The operator asked to compare two past runs (indices into setPastRuns' list): answer with
  // showComparison.
  void compareRequested(int a, int b);

 private:
  std::vector<RunRecord> runs_;
  ScoreValues scores_;
  QLabel* operator_ = nullptr;
  std::array<QProgressBar*, 5> bars_{};
  QLabel* failures_ = nullptr;
  QGroupBox* live_ = nullptr;
  QWidget* report_page_ = nullptr;  // shown instead of live_ when the track is done
  QTextBrowser* report_ = nullptr;
  QTableWidget* table_ = nullptr;
  QWidget* compare_page_ = nullptr;  // shown instead of live_ while comparing
  RunComparePlot* compare_ = nullptr;
  QPushButton* compare_button_ = nullptr;

  void updateCompareButton();
};

}  // namespace ebba::widgets
