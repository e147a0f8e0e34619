// Checks of the editor's layout as drawn, over the widget table (`_widgetRects()`): what a user
// would see as a control covered by another, cut off, or too small for a finger. Each returns
// a list of problems in words (empty: none), so that a test can say all of them at once.

// Rectangles that are not controls: the status line, the 3D view (the controls over it are
// windows of their own) and the preview picture.
const notControls = new Set(['status', 'view', 'preview.image']);
const isControl = (r) => !notControls.has(r.id) && r.w >= 2 && r.h >= 2;
const describe = (r) => `${r.id} (${Math.round(r.x)},${Math.round(r.y)} ${Math.round(r.w)}x${Math.round(r.h)})`;

// No two controls overlap unless one lies in a popup (menu, list, dialog) drawn above the other's
// window. Within one window a control may hold its own parts (a colour button within its row).
export function overlaps(rects) {
  const controls = rects.filter(isControl);
  const problems = [];
  const slack = 1;  // rounding of fractional layouts
  for (let i = 0; i < controls.length; ++i) {
    for (let j = i + 1; j < controls.length; ++j) {
      const a = controls[i], b = controls[j];
      if (a.id === b.id) continue;
      const w = Math.min(a.x + a.w, b.x + b.w) - Math.max(a.x, b.x);
      const h = Math.min(a.y + a.h, b.y + b.h) - Math.max(a.y, b.y);
      if (w <= slack || h <= slack) continue;
      const [below, above] = a.layer <= b.layer ? [a, b] : [b, a];
      if (above.popup && above.layer > below.layer) continue;
      const inside = (p, q) => p.x >= q.x - slack && p.y >= q.y - slack && p.x + p.w <= q.x + q.w + slack && p.y + p.h <= q.y + q.h + slack;
      if (a.layer === b.layer && (inside(a, b) || inside(b, a))) continue;
      problems.push(`${describe(a)} overlaps ${describe(b)}`);
    }
  }
  return problems;
}

// Nothing cut off: no control cut by the side of its window, and every text shown inside a
// control (a label, a list's choice) fits the room the control has for it.
export function clipped(rects) {
  const problems = [];
  for (const r of rects.filter(isControl)) {
    if (r.cut) problems.push(`${describe(r)} is cut by the side of its window`);
    if (r.text && r.room > 0 && r.textW > r.room + 0.5)
      problems.push(`${describe(r)}: "${r.text}" needs ${Math.round(r.textW)} px, has ${Math.round(r.room)}`);
    else if (r.text && r.room <= 0) problems.push(`${describe(r)}: no room for "${r.text}"`);
  }
  return problems;
}

// Every control a finger can reach is at least 44 x 44 px (Apple's and Google's minimum); a
// field is at least 44 px high (its width is its digits').
export function tooSmallForFinger(rects, minimum = 44) {
  const problems = [];
  for (const r of rects.filter((c) => isControl(c) && !c.partly)) {
    const slack = 0.5;
    if (r.h + slack < minimum || (!r.field && r.w + slack < minimum)) problems.push(`${describe(r)} is smaller than ${minimum} px`);
  }
  return problems;
}

// All three, for a state the test names.
export function layoutProblems(rects, { finger = false } = {}) {
  return [...overlaps(rects), ...clipped(rects), ...(finger ? tooSmallForFinger(rects) : [])];
}
