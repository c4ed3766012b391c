// KnowledgePanel: the knowledge base side of the station (thesis 4.4): which library and
// knowledge base, recording on/off, who operates, what was recorded, the last experience
// (b, z, p), the case ranking of the behavior configurator and a slice of the learned model.
#pragma once

#include <QString>
#include <QWidget>
#include <vector>

#include "widgets/widget_types.h"

class QLabel;
class QLineEdit;
class QPushButton;
class QTabWidget;
class QTableWidget;
class QToolButton;
class QTreeWidget;

namespace ebba::widgets {

class ModelSlicePlot;

// One ranked case (thesis 3.6): case similarity s_c from action similarity s_a and state
// context similarity s_z; counter: how often its behavior was evaluated; its behavior b (19
// values in control::Param order, empty if unknown); chosen: the configurator applies it.
struct CaseRankRow {
  int case_id = 0;
  double s_c = 0.0, s_a = 0.0, s_z = 0.0;
  int counter = 0;
  std::vector<double> behavior;
  bool chosen = false;
};

// An experience as shown: behavior b (19), state context z, performance p, in the order of the
// names given to setFeatures().
struct ExperienceView {
  std::vector<double> b, z, p;
};

class KnowledgePanel : public QWidget {
  Q_OBJECT
 public:
  explicit KnowledgePanel(QWidget* parent = nullptr);

  // Names and units of z and p (b comes from control::paramInfo()).
  void setFeatures(const std::vector<FeatureSpec>& context,
                   const std::vector<FeatureSpec>& performance);
  void setLibraryPath(const QString& path);  // also the details toggle's tooltip
  void setKnowledgeBaseId(const QString& id);
  // Display only (no signal).
  void setRecording(bool on);
  bool isRecording() const;
  void setOperatorName(const QString& name);
  QString operatorName() const;
  void setSessionExperiences(int count);
  // Mean number of evaluations per behavior in the knowledge base.
  void setEvaluationsPerBehavior(double mean);
  void setLastExperience(const ExperienceView& e);
  // Shows the first topN() rows (ranked best first by the caller): similarities, count, then
  // one column per behavior parameter; the chosen case (row.chosen, or setChosenCase) is marked
  // with a star and highlighted.
  void setCaseRanking(const std::vector<CaseRankRow>& rows);
  // Marks the case the configurator chose (-1: none beyond the rows' own flags).
  void setChosenCase(int case_id);
  int chosenCase() const { return chosen_case_; }
  // The table row marked as chosen (-1: none).
  int chosenRow() const;
  void setTopN(int n);
  int topN() const { return top_n_; }

  // The collapsible section with library, knowledge base id, evaluations, merge and export
  // (collapsed at first; the library path is also the toggle's tooltip).
  void setDetailsVisible(bool visible);
  bool detailsVisible() const;

  // The tabs below: the last experience, the case ranking, the model slice.
  enum class Page { LastExperience = 0, CaseRanking = 1, ModelSlice = 2 };
  void showPage(Page page);
  Page page() const;

  ModelSlicePlot* modelSlice() const { return slice_; }
  QTableWidget* rankingTable() const { return ranking_; }
  QTreeWidget* experienceTree() const { return experience_; }
  QPushButton* recordButton() const { return record_; }
  QLineEdit* operatorEdit() const { return operator_; }

 signals:
  void recordingToggled(bool on);
  void operatorNameChanged(const QString& name);
  // A knowledge base file to merge into the current one / to export the current one to.
  void mergeRequested(const QString& file);
  void exportRequested(const QString& file);

 private:
  void showRecording(bool on);

  std::vector<FeatureSpec> context_, performance_;
  std::vector<CaseRankRow> ranking_rows_;
  int top_n_ = 10;
  int chosen_case_ = -1;
  QWidget* details_ = nullptr;
  QToolButton* details_toggle_ = nullptr;
  QLabel* library_ = nullptr;
  QLabel* kb_id_ = nullptr;
  QPushButton* record_ = nullptr;
  QLineEdit* operator_ = nullptr;
  QLabel* session_ = nullptr;
  QLabel* evaluations_ = nullptr;
  QTabWidget* tabs_ = nullptr;
  QTreeWidget* experience_ = nullptr;
  QTableWidget* ranking_ = nullptr;
  ModelSlicePlot* slice_ = nullptr;
  QString last_dir_;
};

}  // namespace ebba::widgets
