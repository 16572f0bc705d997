#pragma once
// Pick layers of a support graph: above[i] lists the bodies resting on body i. Bodies that rest
// on each other in a cycle (interlocked parts) form one group with one layer; a group nothing
// outside it rests on has layer 0, any other 1 + the largest layer of the groups resting on it.
// Tarjan's strongly connected components, then the longest path down the condensation.
#include <algorithm>
#include <functional>
#include <vector>

namespace binsynth {

inline std::vector<int> pileLayers(const std::vector<std::vector<int>>& above) {
  const int n = static_cast<int>(above.size());
  std::vector<int> index(n, -1), low(n, 0), group(n, -1), stack;
  std::vector<char> onStack(n, 0);
  int next = 0, groups = 0;
  std::function<void(int)> visit = [&](int v) {
    index[v] = low[v] = next++;
    stack.push_back(v);
    onStack[v] = 1;
    for (const int w : above[v]) {
      if (index[w] < 0) {
        visit(w);
        low[v] = std::min(low[v], low[w]);
      } else if (onStack[w]) {
        low[v] = std::min(low[v], index[w]);
      }
    }
    if (low[v] == index[v]) {
      int w;
      do {
        w = stack.back();
        stack.pop_back();
        onStack[w] = 0;
        group[w] = groups;
      } while (w != v);
      ++groups;
    }
  };
  for (int v = 0; v < n; ++v)
    if (index[v] < 0) visit(v);
  // Tarjan numbers a group after every group it reaches: the groups resting on it come first.
  std::vector<int> groupLayer(groups, 0);
  std::vector<std::vector<int>> members(groups);
  for (int v = 0; v < n; ++v) members[group[v]].push_back(v);
  for (int g = 0; g < groups; ++g)
    for (const int v : members[g])
      for (const int w : above[v])
        if (group[w] != g) groupLayer[g] = std::max(groupLayer[g], groupLayer[group[w]] + 1);
  std::vector<int> layer(n);
  for (int v = 0; v < n; ++v) layer[v] = groupLayer[group[v]];
  return layer;
}

}  // namespace binsynth
