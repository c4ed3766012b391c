// Waiting in GUI tests: the event loop keeps running (QTest::qWait) until a condition holds.
#pragma once

#include <QElapsedTimer>
#include <QTest>
#include <functional>

// True once `cond` holds; false after timeout_ms without it.
inline bool waitUntil(const std::function<bool()>& cond, int timeout_ms = 60000) {
  QElapsedTimer t;
  t.start();
  while (!cond()) {
    if (t.elapsed() > timeout_ms) return false;
    QTest::qWait(20);
  }
  return true;
}
