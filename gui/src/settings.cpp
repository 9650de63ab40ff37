#include "regrasp/gui/settings.h"

#include <QFileInfo>

void regraspInitStudioResources();

namespace regrasp::gui {

StudioSettings::StudioSettings(bool persistent) {
  regraspInitStudioResources();
  defaults_ = std::make_unique<QSettings>(QStringLiteral(":/studio-defaults.ini"), QSettings::IniFormat);
  if (persistent)
    user_ = std::make_unique<QSettings>(QSettings::IniFormat, QSettings::UserScope,
                                        QStringLiteral("Regrasp"), QStringLiteral("regrasp-studio"));
}

QVariant StudioSettings::value(const QString& key) const {
  if (user_ && user_->contains(key)) return user_->value(key);
  return defaults_->value(key);
}

void StudioSettings::setValue(const QString& key, const QVariant& value) {
  if (user_) user_->setValue(key, value);
}

QStringList StudioSettings::recentFiles() const {
  const QStringList stored = user_ ? user_->value(QStringLiteral("recentFiles")).toStringList() : sessionRecent_;
  QStringList out;
  for (const QString& f : stored)
    if (QFileInfo::exists(f) && !out.contains(f) && out.size() < kMaxRecent) out << f;
  return out;
}

void StudioSettings::addRecentFile(const QString& path) {
  const QString abs = QFileInfo(path).absoluteFilePath();
  QStringList list = recentFiles();
  list.removeAll(abs);
  list.prepend(abs);
  while (list.size() > kMaxRecent) list.removeLast();
  if (user_) user_->setValue(QStringLiteral("recentFiles"), list);
  else sessionRecent_ = list;
}

void StudioSettings::clearRecentFiles() {
  if (user_) user_->remove(QStringLiteral("recentFiles"));
  sessionRecent_.clear();
}

QByteArray StudioSettings::windowGeometry() const {
  return user_ ? user_->value(QStringLiteral("window/geometry")).toByteArray() : QByteArray();
}

QByteArray StudioSettings::windowState() const {
  return user_ ? user_->value(QStringLiteral("window/state")).toByteArray() : QByteArray();
}

void StudioSettings::saveWindow(const QByteArray& geometry, const QByteArray& state) {
  if (!user_) return;
  user_->setValue(QStringLiteral("window/geometry"), geometry);
  user_->setValue(QStringLiteral("window/state"), state);
}

}  // namespace regrasp::gui
