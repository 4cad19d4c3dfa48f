#include "tf_tree.hpp"

namespace pm::rosbag {

std::string frameName(std::string f) {
  if (!f.empty() && f.front() == '/') f.erase(0, 1);
  return f;
}

void TfTree::set(const TransformMsg& t, bool is_static) {
  Link& l = links_[frameName(t.child_frame_id)];
  l.parent = frameName(t.header.frame_id);
  l.transform = t.transform;
  l.is_static = l.is_static || is_static;
  l.known = true;
  if (l.is_static) {
    l.history.clear();  // a static link holds at every time
    return;
  }
  l.history[t.header.stampSeconds()] = t.transform;
  const double newest = l.history.rbegin()->first;
  while (l.history.size() > 2 && l.history.begin()->first < newest - kHistorySeconds)
    l.history.erase(l.history.begin());
}

void TfTree::declare(const TransformMsg& t) {
  Link& l = links_[frameName(t.child_frame_id)];
  if (!l.known) l.parent = frameName(t.header.frame_id);
}

std::optional<Eigen::Isometry3d> TfTree::valueAt(const Link& l, std::optional<double> t) {
  if (!t || l.history.empty()) return l.transform;
  const auto after = l.history.lower_bound(*t);
  if (after == l.history.end()) return l.history.rbegin()->second;  // held at the newest
  if (after->first == *t) return after->second;                     // exactly this stamp
  if (after == l.history.begin()) return std::nullopt;              // before the first
  const auto before = std::prev(after);
  const double s = (*t - before->first) / (after->first - before->first);
  const Eigen::Quaterniond qa(before->second.linear()), qb(after->second.linear());
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = qa.slerp(s, qb).normalized().toRotationMatrix();
  out.translation() = (1.0 - s) * before->second.translation() + s * after->second.translation();
  return out;
}

std::optional<Eigen::Isometry3d> TfTree::lookup(const std::string& target,
                                                const std::string& frame) const {
  return lookupWith(target, frame, std::nullopt);
}

std::optional<Eigen::Isometry3d> TfTree::lookupAt(const std::string& target,
                                                  const std::string& frame, double t) const {
  return lookupWith(target, frame, t);
}

std::optional<Eigen::Isometry3d> TfTree::lookupWith(const std::string& target,
                                                    const std::string& frame,
                                                    std::optional<double> t) const {
  Eigen::Isometry3d up = Eigen::Isometry3d::Identity();
  std::string f = frame;
  for (int i = 0; i < 64 && f != target; ++i) {
    const auto it = links_.find(f);
    if (it == links_.end() || !it->second.known) break;
    const std::optional<Eigen::Isometry3d> v = valueAt(it->second, t);
    if (!v) return std::nullopt;
    up = i == 0 ? *v : *v * up;
    f = it->second.parent;
  }
  if (f == target) return up;
  const auto a = toRoot(target, t), b = toRoot(frame, t);
  if (!a || !b || a->first != b->first) return std::nullopt;
  return a->second.inverse() * b->second;
}

std::optional<std::pair<std::string, Eigen::Isometry3d>> TfTree::toRoot(
    std::string f, std::optional<double> t) const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 64; ++i) {  // a tf loop is not a tree: give up
    const auto it = links_.find(f);
    if (it == links_.end()) return std::make_pair(f, T);
    if (!it->second.known) return std::nullopt;
    const std::optional<Eigen::Isometry3d> v = valueAt(it->second, t);
    if (!v) return std::nullopt;
    T = *v * T;
    f = it->second.parent;
  }
  return std::nullopt;
}

bool TfTree::covers(const std::string& target, const std::string& frame, double t) const {
  const auto fresh = [t](const Link& l) {
    return l.known && (l.is_static || (!l.history.empty() && l.history.rbegin()->first >= t));
  };
  // target above frame (base_link above the laser): only the links between them count
  std::string f = frame;
  for (int i = 0; i < 64 && f != target; ++i) {
    const auto it = links_.find(f);
    if (it == links_.end()) break;
    if (!fresh(it->second)) return false;
    f = it->second.parent;
  }
  if (f == target) return true;
  // else every link from the target up to the root as well
  f = target;
  for (int i = 0; i < 64; ++i) {
    const auto it = links_.find(f);
    if (it == links_.end()) break;
    if (!fresh(it->second)) return false;
    f = it->second.parent;
  }
  return true;
}

bool TfTree::connected(const std::string& target, const std::string& frame) const {
  const auto root = [&](std::string f) {
    for (int i = 0; i < 64; ++i) {
      const auto it = links_.find(f);
      if (it == links_.end()) return f;
      f = it->second.parent;
    }
    return std::string();
  };
  const std::string r = root(target);
  return !r.empty() && r == root(frame);
}

bool TfTree::onPath(const std::string& child, const std::string& frame,
                    const std::string& ancestor) const {
  std::string f = frame;
  for (int i = 0; i < 64 && f != ancestor; ++i) {
    if (f == child) return true;
    const auto it = links_.find(f);
    if (it == links_.end()) return false;
    f = it->second.parent;
  }
  return false;
}

std::string TfTree::describe() const {
  std::string s;
  for (const auto& [child, l] : links_) {
    s += (s.empty() ? "" : ", ") + l.parent + " -> " + child + (l.is_static ? " (static)" : "");
  }
  return s.empty() ? "none" : s;
}

}  // namespace pm::rosbag
