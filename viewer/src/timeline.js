// Time look-ups of the replay: both arrays are sorted by time.

/// Index of the last state at or before t (0 before the first).
export function stateIndex(times, t) {
  let lo = 0;
  let hi = times.length - 1;
  if (t >= times[hi]) return hi;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (times[mid] <= t) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

/// The last message published at or before t (items sorted by .t), or null.
export function lastAtOrBefore(items, t) {
  let lo = 0;
  let hi = items.length - 1;
  let found = null;
  while (lo <= hi) {
    const mid = (lo + hi) >> 1;
    if (items[mid].t <= t) {
      found = items[mid];
      lo = mid + 1;
    } else {
      hi = mid - 1;
    }
  }
  return found;
}
