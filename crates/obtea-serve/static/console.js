// The obtea console: instruction → goal → tree, drawn as SVG; the world state as toggles;
// step/run through POST /api/simulate with the ticked path highlighted. Hand-written, no
// dependencies: the tree layout is left to right (depth across, leaves stacked), which keeps
// wide Fallbacks of VirtualHome-size trees readable.
"use strict";

const $ = (id) => document.getElementById(id);
const SVG_NS = "http://www.w3.org/2000/svg";
const ui = {
  scenarios: [], scenario: null, goal: null, tree: null, cost: null,
  state: [], initialState: [], changed: new Set(), collapsed: new Set(),
  view: { x: 20, y: 20, k: 1 }, lastTick: null, running: false, done: false, ticks: 0,
};

async function api(path, body) {
  const opt = body === undefined ? {} : {
    method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body),
  };
  const r = await fetch(path, opt);
  const data = await r.json().catch(() => ({ error: `HTTP ${r.status}`, kind: "internal" }));
  if (!r.ok) { const e = new Error(data.error || `HTTP ${r.status}`); e.api = data; throw e; }
  return data;
}

function el(tag, attrs = {}, text) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text !== undefined) e.textContent = text;
  return e;
}

function svg(tag, attrs = {}, text) {
  const e = document.createElementNS(SVG_NS, tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text !== undefined) e.textContent = text;
  return e;
}

function showError(target, err) {
  target.replaceChildren(el("div", { class: "error" }, err.message));
}

// ---- scenarios and the world state ----

async function loadScenarios() {
  const data = await api("/api/scenarios");
  ui.scenarios = data.scenarios;
  const sel = $("scenario");
  for (const s of ui.scenarios) sel.append(el("option", { value: s.name }, s.name));
}

function selectScenario(name) {
  ui.scenario = ui.scenarios.find((s) => s.name === name) || ui.scenarios[0];
  $("scenario").value = ui.scenario.name;
  const c = ui.scenario.counts;
  $("scenario-info").textContent =
    `${c.objects} objects · ${c.actions} ground actions · ${c.atoms} atoms`;
  ui.initialState = ui.scenario.initial_state.slice();
  resetState();
  clearTree();
  if (ui.scenario.default_goal && !$("goal").value) $("goal").placeholder = ui.scenario.default_goal;
}

function resetState() {
  ui.state = ui.initialState.slice();
  ui.changed.clear();
  ui.lastTick = null; ui.done = false; ui.ticks = 0;
  $("log").replaceChildren();
  $("run-status").replaceChildren();
  renderAtoms();
  if (ui.tree) drawTree();
}

function renderAtoms() {
  const filter = $("atom-filter").value.trim().toLowerCase();
  const on = new Set(ui.state);
  const list = $("atoms");
  list.replaceChildren();
  const atoms = ui.scenario.atoms.filter((a) => !filter || a.toLowerCase().includes(filter));
  // True atoms first, then the rest; at most 300 shown (filter for more).
  atoms.sort((a, b) => (on.has(b) - on.has(a)) || a.localeCompare(b));
  for (const a of atoms.slice(0, 300)) {
    const box = el("input", { type: "checkbox", "data-atom": a });
    box.checked = on.has(a);
    box.addEventListener("change", () => toggleAtom(a, box.checked));
    const cls = (on.has(a) ? "true" : "") + (ui.changed.has(a) ? " changed" : "");
    const li = el("li", { class: cls });
    const label = el("label");
    label.append(box, document.createTextNode(a));
    li.append(label);
    list.append(li);
  }
  $("state-count").textContent = `(${ui.state.length} true${atoms.length > 300 ? ", 300 shown" : ""})`;
}

function toggleAtom(atom, value) {
  ui.state = value ? ui.state.concat([atom]) : ui.state.filter((a) => a !== atom);
  if (ui.changed.has(atom)) ui.changed.delete(atom); else ui.changed.add(atom);
  ui.done = false;
  const li = el("li", { class: "recovered" },
    `world changed: ${atom} is now ${value ? "true" : "false"} — step to see the tree react`);
  $("log").append(li);
  renderAtoms();
}

// ---- interpretation ----

// The instruction with the byte ranges the parser did not account for marked.
function markedInstruction(text, spans) {
  const bytes = new TextEncoder().encode(text);
  const dec = new TextDecoder();
  const out = el("div", { class: "said" });
  let at = 0;
  for (const s of spans.slice().sort((a, b) => a.start - b.start)) {
    if (s.start < at) continue;
    out.append(document.createTextNode(dec.decode(bytes.slice(at, s.start))));
    out.append(el("mark", { title: "not understood" }, dec.decode(bytes.slice(s.start, s.end))));
    at = s.end;
  }
  out.append(document.createTextNode(dec.decode(bytes.slice(at))));
  return out;
}

async function interpret(answer) {
  const text = $("instruction").value.trim();
  if (!text) return;
  const box = $("interpretation"), clar = $("clarification");
  clar.replaceChildren();
  try {
    const body = { scenario: ui.scenario.name, instruction: text };
    if (answer !== undefined) body.answer = answer;
    const r = await api("/api/interpret", body);
    box.replaceChildren(markedInstruction(r.instruction, r.not_understood));
    const conf = el("div", { class: "muted" }, `confidence ${r.confidence.toFixed(2)}` +
      (r.not_understood.length ? ` · not understood: ${r.not_understood.map((s) => s.text).join(", ")}` : ""));
    if (r.answered) conf.textContent += ` · answered “${r.answered.option}”`;
    box.append(conf);
    if (r.goal) {
      const g = el("div");
      g.append(document.createTextNode("Goal: "), el("span", { class: "goal-text", id: "interpreted-goal" }, r.goal));
      box.append(g);
      $("goal").value = r.goal;
      setLink({ instruction: text });
      await plan();
    } else if (r.clarification) {
      clar.append(el("div", { class: "question" }, r.clarification.question));
      const opts = el("div", { class: "options" });
      r.clarification.options.forEach((o, i) => {
        const b = el("button", { "data-option": o, title: `answer ${i + 1}` }, o);
        b.addEventListener("click", () => interpret(o));
        opts.append(b);
      });
      clar.append(opts);
    }
  } catch (e) { showError(box, e); }
}

// ---- planning ----

function setLink(params) {
  const q = new URLSearchParams({ scenario: ui.scenario.name, ...params });
  history.replaceState(null, "", `/?${q}`);
}

async function plan() {
  const goal = $("goal").value.trim() || ui.scenario.default_goal || "";
  const info = $("plan-info");
  if (!goal) return;
  try {
    const r = await api("/api/plan", { scenario: ui.scenario.name, goal });
    ui.goal = goal; ui.tree = r.tree; ui.cost = r.cost;
    collapseLargeTree(r.tree);
    info.replaceChildren(el("div", {}, `cost ${r.cost} · ${r.tree_size.nodes} nodes (${r.tree_size.conditions} conditions, ${r.tree_size.actions} actions) · planned in ${(r.time_s * 1000).toFixed(2)} ms`));
    if (!$("instruction").value.trim()) setLink({ goal });
    resetState();
    fit();
  } catch (e) { showError(info, e); clearTree(); }
}

// Sub-trees collapsed so that a big tree opens readable: the deepest level at which at most
// VISIBLE_NODES nodes show is drawn, the composites on it folded (click one to open it).
const VISIBLE_NODES = 400;
function collapseLargeTree(root) {
  ui.collapsed.clear();
  const levels = [];
  let nextId = 0;
  (function visit(n, depth) {
    const id = nextId++;
    (levels[depth] = levels[depth] || []).push({ id, composite: !!(n.children || n.child) });
    for (const c of n.children || (n.child ? [n.child] : [])) visit(c, depth + 1);
  })(root, 0);
  let shown = 0, depth = 0;
  while (depth + 1 < levels.length && shown + levels[depth].length + levels[depth + 1].length <= VISIBLE_NODES) {
    shown += levels[depth].length; depth++;
  }
  if (depth + 1 < levels.length) for (const n of levels[depth]) if (n.composite) ui.collapsed.add(n.id);
}

function clearTree() {
  ui.tree = null;
  $("viewport").replaceChildren();
  $("message").textContent = "";
}

// ---- stepping ----

async function step() {
  if (!ui.tree || ui.done) return false;
  try {
    const r = await api("/api/simulate", {
      scenario: ui.scenario.name, goal: ui.goal, tree: ui.tree, state: ui.state, steps: 1,
    });
    const t = r.ticks[0];
    ui.state = t.state;
    ui.lastTick = t;
    const n = ++ui.ticks;
    const line = t.action ? `${t.action}` : `tree returned ${t.status}`;
    const li = el("li", {}, line);
    if (t.replanned) {
      ui.tree = t.replanned.tree;
      collapseLargeTree(ui.tree);
      li.className = "recovered";
      li.textContent = `no condition held: replanned (cost to goal ${t.replanned.cost})`;
      $("message").textContent = `No condition of the tree held in the changed world: a new tree was planned from this state (cost ${t.replanned.cost}).`;
    } else if (ui.changed.size && t.action) {
      $("message").textContent = `The tree reacted to the changed world: it chose ${t.action} from the first condition that holds.`;
      ui.changed.clear();
    }
    $("log").append(li);
    li.scrollIntoView({ block: "nearest" });
    const status = $("run-status");
    if (r.outcome === "success") {
      ui.done = true;
      status.replaceChildren(el("span", { class: "ok", id: "success" }, "✓ goal reached"));
      $("message").textContent = `Goal reached: ${ui.goal} holds.`;
    } else if (r.outcome !== "steps") {
      ui.done = true;
      status.replaceChildren(el("span", { class: "error" }, `stopped: ${r.outcome}`));
    } else {
      status.replaceChildren(el("span", { class: "muted" }, `tick ${n}: ${t.status}`));
    }
    renderAtoms();
    if (t.replanned) fit(); else drawTree();
    return !ui.done;
  } catch (e) { showError($("run-status"), e); return false; }
}

async function run() {
  if (ui.running) return;
  ui.running = true;
  try {
    for (let i = 0; i < 500 && (await step()); i++) await new Promise((ok) => setTimeout(ok, 350));
  } finally { ui.running = false; }
}

// ---- the diagram ----

const H = 30, GAP_Y = 10, GAP_X = 46, GLYPH = 30;

function label(n) {
  switch (n.type) {
    case "condition": return n.literals.length ? n.literals.join(" ∧ ") : "true";
    case "action": return n.name;
    default: return "";
  }
}

function textWidth(s) { return Math.max(24, s.length * 7 + 18); }

// Lays the visible tree out; ids are pre-order positions in the whole tree (what the API's
// ticked path names), counted also through collapsed sub-trees.
function layout(root) {
  const nodes = [], edges = [];
  let nextId = 0, leafY = 0;
  function size(n) { return 1 + (n.children || (n.child ? [n.child] : [])).reduce((s, c) => s + size(c), 0); }
  function visit(n, depth, x) {
    const id = nextId++;
    const kids = n.children || (n.child ? [n.child] : []);
    const composite = n.type === "fallback" || n.type === "sequence" || n.type === "inverter";
    const text = label(n);
    const w = composite ? GLYPH : textWidth(text);
    const node = { id, n, depth, x, w, composite, text, kids: [] };
    nodes.push(node);
    if (kids.length && !ui.collapsed.has(id)) {
      for (const c of kids) {
        const child = visit(c, depth + 1, x + w + GAP_X);
        node.kids.push(child);
        edges.push([node, child]);
      }
      node.y = (node.kids[0].y + node.kids[node.kids.length - 1].y) / 2;
    } else {
      for (const c of kids) nextId += size(c);
      node.hidden = kids.reduce((s, c) => s + size(c), 0);
      node.y = leafY; leafY += H + GAP_Y;
    }
    return node;
  }
  visit(root, 0, 0);
  return { nodes, edges, height: leafY };
}

function drawTree() {
  const vp = $("viewport");
  vp.replaceChildren();
  if (!ui.tree) return;
  const { nodes, edges } = layout(ui.tree);
  const visited = new Map((ui.lastTick ? ui.lastTick.path : []).map((v) => [v.node, v.status]));
  const taken = ui.lastTick && ui.lastTick.action;
  for (const [a, b] of edges) {
    const x1 = a.x + a.w, y1 = a.y + H / 2, x2 = b.x, y2 = b.y + H / 2, mx = (x1 + x2) / 2;
    const on = visited.has(a.id) && visited.has(b.id);
    vp.append(svg("path", { class: "edge" + (on ? " visited" : ""), d: `M${x1},${y1} C${mx},${y1} ${mx},${y2} ${x2},${y2}` }));
  }
  for (const d of nodes) {
    const kind = d.n.type;
    const st = visited.get(d.id);
    let cls = `node ${kind}` + (d.composite ? " composite" : "") + (st ? ` visited-${st.toLowerCase()}` : "");
    if (kind === "action" && taken === d.n.name && st === "Running") cls += " taken";
    const g = svg("g", { class: cls, transform: `translate(${d.x},${d.y})`, "data-id": d.id, "data-kind": kind });
    if (d.text) g.setAttribute("data-label", d.text);
    const title = svg("title", {}, kind + (d.text ? `: ${d.text}` : "") +
      (d.n.cost !== undefined ? ` (cost ${kind === "action" ? "" : "to goal "}${d.n.cost})` : ""));
    g.append(title);
    const rx = kind === "condition" ? H / 2 : 5;
    g.append(svg("rect", { width: d.w, height: H, rx, ry: rx }));
    if (d.composite) {
      const glyph = kind === "fallback" ? "?" : kind === "sequence" ? "→" : "¬";
      g.append(svg("text", { class: "glyph", x: d.w / 2, y: H / 2 + 1 }, glyph));
      if (d.n.cost !== undefined) g.append(svg("text", { class: "cost", x: d.w / 2 - 6, y: -7 }, `${d.n.cost}`));
      if (d.hidden) g.append(svg("text", { class: "collapsed-mark", x: d.w + 6, y: H / 2 }, `+${d.hidden} nodes`));
      g.addEventListener("click", (ev) => {
        ev.stopPropagation();
        if (ui.collapsed.has(d.id)) ui.collapsed.delete(d.id); else ui.collapsed.add(d.id);
        drawTree();
      });
    } else {
      g.append(svg("text", { x: 9, y: H / 2 + 1 }, d.text));
      if (kind === "action" && d.n.cost !== undefined) g.append(svg("text", { class: "cost", x: d.w + 5, y: H / 2 + 1 }, `[${d.n.cost}]`));
    }
    vp.append(g);
  }
  applyView();
}

function applyView() {
  const v = ui.view;
  $("viewport").setAttribute("transform", `translate(${v.x},${v.y}) scale(${v.k})`);
}

function fit() {
  drawTree();
  const box = $("viewport").getBBox(), area = $("tree").getBoundingClientRect();
  if (!box.width || !area.width) return;
  // Whole tree when it fits at a readable size; a tall one is shown from its top at the
  // smallest readable scale, to be panned (drag) or zoomed (wheel, +/−).
  const k = Math.min(1.4, Math.max(0.6, Math.min((area.width - 40) / box.width, (area.height - 40) / (box.height + 20))));
  ui.view = { k, x: 20 - box.x * k, y: 24 - box.y * k };
  applyView();
}

function zoom(factor, cx, cy) {
  const v = ui.view, k = Math.min(4, Math.max(0.05, v.k * factor));
  v.x = cx - (cx - v.x) * (k / v.k); v.y = cy - (cy - v.y) * (k / v.k); v.k = k;
  applyView();
}

function installPanZoom() {
  const area = $("tree");
  area.addEventListener("wheel", (e) => {
    e.preventDefault();
    const r = area.getBoundingClientRect();
    zoom(e.deltaY < 0 ? 1.15 : 1 / 1.15, e.clientX - r.left, e.clientY - r.top);
  }, { passive: false });
  let drag = null;
  area.addEventListener("pointerdown", (e) => {
    if (e.target.closest(".composite")) return;
    drag = { x: e.clientX, y: e.clientY, vx: ui.view.x, vy: ui.view.y };
    area.classList.add("panning");
  });
  window.addEventListener("pointermove", (e) => {
    if (!drag) return;
    ui.view.x = drag.vx + e.clientX - drag.x; ui.view.y = drag.vy + e.clientY - drag.y;
    applyView();
  });
  window.addEventListener("pointerup", () => { drag = null; area.classList.remove("panning"); });
  const centre = () => { const r = area.getBoundingClientRect(); return [r.width / 2, r.height / 2]; };
  $("zoom-in").addEventListener("click", () => zoom(1.25, ...centre()));
  $("zoom-out").addEventListener("click", () => zoom(1 / 1.25, ...centre()));
  $("fit").addEventListener("click", fit);
  $("expand").addEventListener("click", () => { ui.collapsed.clear(); fit(); });
}

// ---- export ----

async function exportAs(format) {
  if (!ui.tree && format !== "pddl") return;
  try {
    const body = { scenario: ui.scenario.name, format, goal: ui.goal || undefined };
    if (format !== "pddl") body.tree = ui.tree;
    const r = await api("/api/export", body);
    for (const f of r.files) {
      const a = el("a", { href: URL.createObjectURL(new Blob([f.text], { type: f.media_type })), download: f.name });
      document.body.append(a); a.click(); a.remove();
    }
    $("message").textContent = `Exported ${r.files.map((f) => f.name).join(", ")}.`;
  } catch (e) { $("message").textContent = e.message; }
}

// ---- start-up ----

async function start() {
  installPanZoom();
  await loadScenarios();
  const q = new URLSearchParams(location.search);
  selectScenario(q.get("scenario") || "cafe");
  $("scenario").addEventListener("change", (e) => { $("goal").value = ""; selectScenario(e.target.value); });
  $("interpret").addEventListener("click", () => interpret());
  $("instruction").addEventListener("keydown", (e) => { if (e.key === "Enter" && !e.shiftKey) { e.preventDefault(); interpret(); } });
  $("plan").addEventListener("click", () => { $("instruction").value = ""; plan(); });
  $("goal").addEventListener("keydown", (e) => { if (e.key === "Enter") { $("instruction").value = ""; plan(); } });
  $("step").addEventListener("click", step);
  $("run").addEventListener("click", run);
  $("reset").addEventListener("click", resetState);
  $("atom-filter").addEventListener("input", renderAtoms);
  for (const b of document.querySelectorAll("#toolbar .export button")) b.addEventListener("click", () => exportAs(b.dataset.format));
  window.addEventListener("resize", applyView);
  if (q.get("goal")) { $("goal").value = q.get("goal"); await plan(); }
  else if (q.get("instruction")) { $("instruction").value = q.get("instruction"); await interpret(); }
  document.body.setAttribute("data-ready", "1");
}

start().catch((e) => { $("message").textContent = `cannot start the console: ${e.message}`; });
