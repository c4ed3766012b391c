// ebba-station: the operator station (Qt GUI).
#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <QAction>
#include <QApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QMessageBox>
#include <QSettings>
#include <QSocketNotifier>
#include <QTimer>
#include <algorithm>
#include <cerrno>
#include <clocale>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "app/gui/main_window.h"
#include "core/input_error.h"
#include "core/resources.h"
#include "widgets/run_control.h"
#include "widgets/scene_view.h"

namespace {

// SIGTERM and SIGINT close the window as Quit would (settings saved, the run closed, the
// library closed after its last experience): the handler only writes the signal's number into
// a pipe (async-signal-safe); the event loop reads it.
int g_signal_pipe[2] = {-1, -1};

void onTerminationSignal(int sig) {
  const unsigned char c = static_cast<unsigned char>(sig);
  const int saved = errno;
  [[maybe_unused]] const ssize_t n = ::write(g_signal_pipe[1], &c, 1);
  errno = saved;
}

bool installTerminationHandlers() {
  if (::pipe2(g_signal_pipe, O_CLOEXEC | O_NONBLOCK) != 0) return false;
  struct sigaction sa {};
  sa.sa_handler = onTerminationSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  return ::sigaction(SIGTERM, &sa, nullptr) == 0 && ::sigaction(SIGINT, &sa, nullptr) == 0;
}

// A start-up error: stderr, and for an operator who started the station from a desktop (no
// terminal to read) a dialog; a batch run (--quit-after) never waits for one.
int refuseToStart(const std::string& message, int status, bool interactive) {
  std::cerr << "ebba-station: error: " << message << "\n";
  if (interactive) {
    QMessageBox::critical(
        nullptr, QObject::tr("EBBA operator station"),
        QObject::tr("The station cannot start:\n\n%1").arg(QString::fromStdString(message)));
  }
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  // Before anything else, so that a signal during start-up also ends cleanly.
  if (!installTerminationHandlers()) {
    std::perror("ebba-station: error: cannot install the SIGTERM/SIGINT handlers");
    return 1;
  }
  QApplication::setAttribute(Qt::AA_ShareOpenGLContexts);
  QApplication app(argc, argv);
  // QApplication calls setlocale(LC_ALL, "") from LANG: under de_DE the C library's number
  // parsing and printing would use ',' as the decimal point. EBBA's files always use '.', and
  // its parsers are locale-independent (core/number_text.h); numbers in C-library calls of the
  // libraries below (ODE, OSG, SQLite, yaml-cpp) must not change with LANG either, so the
  // numeric category goes back to "C". Messages, dates and text keep the user's locale.
  std::setlocale(LC_NUMERIC, "C");
  QApplication::setApplicationName("ebba-station");
  QApplication::setOrganizationName("EBBA");

  QCommandLineParser parser;
  parser.setApplicationDescription(
      "EBBA operator station: drive and tune legged robots, record knowledge bases.");
  parser.addHelpOption();
  QCommandLineOption robotOpt("robot", "Shipped robot name or robot folder (default: the last).",
                              "R");
  QCommandLineOption trackOpt("track", "Shipped track name or track YAML file (default: the last).",
                              "T");
  QCommandLineOption packageOpt("package-path",
                                "Folders where package:// URIs of URDF meshes are found, before "
                                "$ROS_PACKAGE_PATH (DIR[:DIR...], repeatable).",
                                "DIR");
  QCommandLineOption libraryOpt("library", "Behavior library file to record into and adapt from.",
                                "FILE");
  QCommandLineOption operatorOpt("operator", "Operator name for recordings and scores.", "NAME");
  QCommandLineOption recordOpt("record",
                               "Record from the start (refused, exit status 2, if the library "
                               "cannot hold experiences).");
  QCommandLineOption followOpt("follow-path", "Follow the track's path from the start.");
  QCommandLineOption modeOpt("mode",
                             "Start in this mode: manual, cbr (autonomous case-based) or model "
                             "(autonomous model-based); autonomous modes follow the path.",
                             "MODE", "manual");
  QCommandLineOption velocityOpt(
      "velocity-source",
      "Autonomous modes: step lengths and turn rate from the experience, from eq. 3.9 (eq39), "
      "or eq. 3.9 corrected by the experience (hybrid).",
      "SOURCE", ebba::app::toString(ebba::app::AutonomousOptions{}.velocity_source));
  QCommandLineOption shotOpt("screenshot", "Write a PNG of the whole window (with --quit-after).",
                             "FILE");
  QCommandLineOption quitOpt("quit-after", "Run S seconds of simulated time, then quit.", "S");
  QCommandLineOption statsOpt("stats",
                              "At exit, print JSON frame statistics of the GUI thread and the "
                              "simulation's real-time factor.");
  QCommandLineOption perceptionOpt(
      "perception",
      "Where the state context comes from: ground-truth (the simulator's terrain) or sensed (the "
      "range sensors through the surface map; M shows the map, R the rays).",
      "P", "ground-truth");
  QCommandLineOption perceptionPoseOpt(
      "perception-pose",
      "Sensed perception: place the points with the true pose (truth) or the robot's own "
      "contact odometry and IMU (odometry).",
      "POSE", "truth");
  QCommandLineOption showMapOpt("show-map",
                                "Show the sensed surface map from the start (key M; with "
                                "--perception sensed).");
  QCommandLineOption showRaysOpt("show-rays",
                                 "Show the sensor rays from the start (key R; with --perception "
                                 "sensed).");
  QCommandLineOption speedOpt("speed", "Simulation speed: multiple of real time, 0 = max.", "X",
                              "1");
  parser.addOptions({robotOpt, trackOpt, packageOpt, libraryOpt, operatorOpt, recordOpt, followOpt,
                     modeOpt, velocityOpt, perceptionOpt, perceptionPoseOpt, showMapOpt,
                     showRaysOpt, shotOpt, quitOpt, speedOpt, statsOpt});
  parser.process(app);

  bool ok = true;
  double quitAfter = -1.0;
  if (parser.isSet(quitOpt)) {
    quitAfter = parser.value(quitOpt).toDouble(&ok);
    if (!ok || quitAfter < 0.0) {
      std::cerr << "ebba-station: error: --quit-after needs a number of seconds >= 0\n";
      return 2;
    }
  }
  const bool interactive = quitAfter < 0.0;
  std::vector<std::string> packagePath;
  for (const QString& v : parser.values(packageOpt)) {
    for (const QString& d : v.split(':', Qt::SkipEmptyParts))
      packagePath.push_back(d.toStdString());
  }
  if (parser.isSet(packageOpt) && packagePath.empty()) {
    return refuseToStart("--package-path needs a folder (DIR[:DIR...])", 2, interactive);
  }
  ebba::setRobotPackagePath(packagePath);
  const double speed = parser.value(speedOpt).toDouble(&ok);
  if (!ok || speed < 0.0) return refuseToStart("--speed needs a number >= 0", 2, interactive);
  const QString shot = parser.value(shotOpt);
  ebba::app::Mode mode = ebba::app::Mode::Manual;
  ebba::app::VelocitySource velocitySource{};
  try {
    mode = ebba::app::parseMode(parser.value(modeOpt).toStdString());
    velocitySource = ebba::app::parseVelocitySource(parser.value(velocityOpt).toStdString());
  } catch (const ebba::InputError& e) {
    return refuseToStart(e.what(), 2, interactive);
  }
  ebba::app::Perception perception = ebba::app::Perception::GroundTruth;
  ebba::app::PerceptionPose perceptionPose = ebba::app::PerceptionPose::Truth;
  if (!ebba::app::parsePerception(parser.value(perceptionOpt).toStdString(), &perception)) {
    return refuseToStart("--perception must be sensed or ground-truth, not '" +
                             parser.value(perceptionOpt).toStdString() + "'",
                         2, interactive);
  }
  if (!ebba::app::parsePerceptionPose(parser.value(perceptionPoseOpt).toStdString(),
                                      &perceptionPose)) {
    return refuseToStart("--perception-pose must be truth or odometry, not '" +
                             parser.value(perceptionPoseOpt).toStdString() + "'",
                         2, interactive);
  }
  if ((parser.isSet(showMapOpt) || parser.isSet(showRaysOpt)) &&
      perception != ebba::app::Perception::Sensed) {
    return refuseToStart("--show-map and --show-rays need --perception sensed", 2, interactive);
  }
  if (!shot.isEmpty() && quitAfter < 0.0) {
    std::cerr << "ebba-station: error: --screenshot needs --quit-after S\n";
    return 2;
  }

  ebba::app::StationWindowOptions opts;
  // The last robot, track and operator persist; a screenshot run uses the defaults.
  QSettings settings;
  const bool batch = !shot.isEmpty();
  opts.robot = parser.isSet(robotOpt) ? parser.value(robotOpt).toStdString()
               : batch                ? "hexapod"
                       : settings.value("station/robot", "hexapod").toString().toStdString();
  opts.track = parser.isSet(trackOpt) ? parser.value(trackOpt).toStdString()
               : batch                ? "flat"
                       : settings.value("station/track", "flat").toString().toStdString();
  opts.operator_name =
      parser.isSet(operatorOpt)
          ? parser.value(operatorOpt).toStdString()
          : settings.value("station/operator", "operator").toString().toStdString();
  opts.library = parser.value(libraryOpt).toStdString();
  opts.velocity_source = velocitySource;
  opts.mode = mode;
  opts.perception = perception;
  opts.perception_pose = perceptionPose;
  opts.gl = qEnvironmentVariableIntValue("EBBA_NO_GL") == 0;
  // A screenshot run is a batch job: simulate as fast as possible up to the requested time.
  opts.speed = shot.isEmpty() ? speed : 0.0;
  // ... in the default layout and size, the same on every machine.
  opts.restore_layout = !batch;

  std::unique_ptr<ebba::app::MainWindow> window;
  try {
    window = std::make_unique<ebba::app::MainWindow>(opts);
  } catch (const ebba::InputError& e) {
    return refuseToStart(e.what(), 2, interactive);
  } catch (const std::exception& e) {
    return refuseToStart(e.what(), 1, interactive);
  }
  if (parser.isSet(recordOpt) && !window->canRecord()) {
    // Asked to record and nothing could be stored: the station must not run for nothing.
    return refuseToStart("--record: " + window->libraryError(), 2, interactive);
  }
  // The saved size, or 1280x800; never larger than the screen's available area (frame included,
  // which is known once the window is shown).
  window->fitToScreen();
  window->show();
  QTimer::singleShot(0, window.get(), [w = window.get()] { w->fitToScreen(); });
  if (parser.isSet(recordOpt)) window->setRecording(true);
  if (parser.isSet(followOpt)) window->setFollowPath(true);
  if (parser.isSet(showMapOpt)) window->mapAction()->setChecked(true);
  if (parser.isSet(showRaysOpt)) window->raysAction()->setChecked(true);

  QSocketNotifier signalNotifier(g_signal_pipe[0], QSocketNotifier::Read);
  QObject::connect(&signalNotifier, &QSocketNotifier::activated, window.get(), [&window] {
    unsigned char c = 0;
    while (::read(g_signal_pipe[0], &c, 1) == 1) {
    }
    static bool closing = false;
    if (closing) return;
    closing = true;
    std::cerr << "ebba-station: " << (c == SIGINT ? "SIGINT" : "SIGTERM") << ": closing\n";
    window->close();
    QApplication::quit();
  });

  if (quitAfter >= 0.0) {
    window->runner().pauseAt(quitAfter);
    auto* w = window.get();
    QObject::connect(w, &ebba::app::MainWindow::refreshed, w, [w, quitAfter, shot](double t) {
      if (t + 1e-9 < quitAfter || !w->runner().paused()) return;
      static bool done = false;
      if (done) return;
      done = true;
      // One more frame so the view shows the final snapshot, then grab the whole window.
      QTimer::singleShot(100, w, [w, shot] {
        int rc = 0;
        if (!shot.isEmpty()) {
          const QImage img = w->grab().toImage();
          if (img.isNull() || !img.save(shot, "PNG")) {
            std::cerr << "ebba-station: error: cannot write screenshot " << shot.toStdString()
                      << "\n";
            rc = 1;
          } else {
            std::cout << "screenshot written: " << QFileInfo(shot).absoluteFilePath().toStdString()
                      << "\n";
          }
        }
        QApplication::exit(rc);
      });
    });
  }
  QElapsedTimer wall;
  wall.start();
  const double sim0 = window->station().time();
  const int rc = app.exec();
  if (parser.isSet(statsOpt)) {
    // The GUI thread's frame statistics and how the simulation kept up meanwhile.
    const double secs = wall.elapsed() / 1000.0;
    const int frames = window->sceneView()->framesRendered();
    const double render = window->sceneView()->renderSeconds();
    // Frame time percentiles over the last frames (nearest rank), and the 3D view's share of
    // the window's area.
    std::vector<double> ms = window->sceneView()->frameIntervalsMs();
    std::sort(ms.begin(), ms.end());
    auto pct = [&ms](double q) {
      if (ms.empty()) return 0.0;
      const size_t i = static_cast<size_t>(std::ceil(q * static_cast<double>(ms.size()))) - 1;
      return ms[std::min(i, ms.size() - 1)];
    };
    const QSize v = window->sceneView()->size(), w = window->size();
    const double share = w.isEmpty() ? 0.0
                                     : static_cast<double>(v.width()) * v.height() /
                                           (static_cast<double>(w.width()) * w.height());
    const double simS = window->station().time() - sim0;
    const std::string requested = opts.speed > 0.0 ? std::to_string(opts.speed)
                                                   : std::string("null");  // 0: as fast as it can
    std::printf(
        "{\"frames\": %d, \"wall_s\": %.3f, \"fps\": %.1f, \"render_ms_per_frame\": %.2f, "
        "\"frame_ms\": {\"p50\": %.2f, \"p95\": %.2f, \"p99\": %.2f, \"max\": %.2f, \"n\": %zu}, "
        "\"sim_time_s\": %.3f, \"real_time_factor\": %.3f, \"real_time_factor_requested\": %s, "
        "\"view_share\": %.3f, \"gl\": %s}\n",
        frames, secs, frames / std::max(1e-9, secs), frames ? 1000.0 * render / frames : 0.0,
        pct(0.5), pct(0.95), pct(0.99), ms.empty() ? 0.0 : ms.back(), ms.size(), simS,
        simS / std::max(1e-9, secs), requested.c_str(), share,
        window->sceneView()->hasGl() ? "true" : "false");
  }
  return rc;
}
