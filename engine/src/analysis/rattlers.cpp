#include "granular/rattlers.hpp"

namespace granular {

Rattlers find_rattlers(const State& s, const std::vector<Contact>& contacts) {
  const int n = s.n_free;
  Rattlers r;
  r.is_rattler.assign(static_cast<std::size_t>(n), 0);
  // Free-free adjacency (CSR) and contact counts; wall contacts count but walls
  // are never removed.
  std::vector<int> degree(static_cast<std::size_t>(n), 0), first(static_cast<std::size_t>(n) + 1, 0);
  for (const Contact& c : contacts) {
    ++degree[c.i];
    if (c.j < n) ++degree[c.j], ++first[c.i + 1], ++first[c.j + 1];
  }
  for (int i = 0; i < n; ++i) first[i + 1] += first[i];
  std::vector<int> adj(static_cast<std::size_t>(first[n])), fill(first.begin(), first.end() - 1);
  for (const Contact& c : contacts)
    if (c.j < n) adj[fill[c.i]++] = c.j, adj[fill[c.j]++] = c.i;
  std::vector<int> queue;
  for (int i = 0; i < n; ++i)
    if (degree[i] < 3) r.is_rattler[i] = 1, queue.push_back(i);
  while (!queue.empty()) {
    const int i = queue.back();
    queue.pop_back();
    for (int k = first[i]; k < first[i + 1]; ++k) {
      const int j = adj[k];
      if (!r.is_rattler[j] && --degree[j] < 3) r.is_rattler[j] = 1, queue.push_back(j);
    }
  }
  for (int i = 0; i < n; ++i) r.count += r.is_rattler[i];
  long long ends = 0;
  for (const Contact& c : contacts) {
    const bool wall = c.j >= n;
    if (r.is_rattler[c.i] || (!wall && r.is_rattler[c.j])) continue;
    ++r.backbone_contacts;
    ends += wall ? 1 : 2;
  }
  const int kept = n - r.count;
  r.z = kept > 0 ? static_cast<double>(ends) / kept : 0.0;
  return r;
}

}  // namespace granular
