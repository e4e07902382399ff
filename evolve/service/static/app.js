// Dashboard of the evolve service: runs list, live fitness chart (server-sent events), best gait,
// trajectory, cancel and download. Plain JS; the API is the same one curl uses.
"use strict";

const ui = {
  token: sessionStorage.getItem("hormodular-token") || "",
  selected: null,
  history: [],
  stream: null,
  viewer: null,
  replayKey: null,
};

const $ = (selector) => document.querySelector(selector);
const fmt = (value, digits = 2) => (value === null || value === undefined ? "–" : Number(value).toFixed(digits));

function headers(extra) {
  const result = Object.assign({}, extra || {});
  if (ui.token) result.Authorization = `Bearer ${ui.token}`;
  return result;
}

async function api(path, options = {}) {
  const response = await fetch(path, Object.assign({}, options, { headers: headers(options.headers) }));
  if (response.status === 401) {
    $("#token-form").hidden = false;
    throw new Error("this service needs a bearer token");
  }
  if (!response.ok) {
    let message = `${response.status} ${response.statusText}`;
    try {
      const body = await response.json();
      if (Array.isArray(body.detail)) {
        message = body.detail.map((e) => `${e.loc.slice(1).join(".")}: ${e.msg}`).join("; ");
      } else if (body.detail) {
        message = body.detail;
      }
    } catch (_ignored) { /* not JSON */ }
    const error = new Error(message);
    error.status = response.status;
    throw error;
  }
  return response;
}

async function refreshHealth() {
  try {
    const health = await (await api("/api/health")).json();
    const down = health.executor_up ? "" : " · executor down, runs wait";
    $("#health").textContent = `${health.database} · ${health.executor} × ${health.workers} · ${health.active_runs} running${down}`;
  } catch (error) {
    $("#health").textContent = error.message;
  }
}

async function loadRobots() {
  try {
    const names = await (await api("/api/robots")).json();
    $("#robot").replaceChildren(...names.map((name) => new Option(name, name)));
  } catch (_ignored) { /* shown by health */ }
}

async function refreshRuns() {
  let runs;
  try {
    runs = await (await api("/api/runs")).json();
  } catch (_ignored) {
    return;
  }
  const rows = runs.map((run) => {
    const row = document.createElement("tr");
    row.dataset.runId = run.id;
    row.className = run.id === ui.selected ? "selected" : "";
    for (const text of [run.id, run.robot, run.optimizer, run.status, `${run.generation}/${run.generations}`, fmt(run.best_speed_cm_s)]) {
      const cell = document.createElement("td");
      cell.textContent = text;
      cell.title = text;
      row.append(cell);
    }
    const badge = document.createElement("span");
    badge.className = `badge ${run.status}`;
    badge.textContent = run.status;
    row.children[3].replaceChildren(badge);
    row.addEventListener("click", () => selectRun(run.id));
    return row;
  });
  $("#runs tbody").replaceChildren(...rows);
}

async function createRun(event) {
  event.preventDefault();
  $("#form-error").textContent = "";
  const form = new FormData();
  const file = $("#robot-file").files[0];
  if (file) {
    form.append("robot_file", file);
  } else {
    form.append("robot", $("#robot").value);
  }
  for (const name of ["optimizer", "population", "generations", "time_s", "seed"]) {
    form.append(name, $(`#${name}`).value);
  }
  try {
    const run = await (await api("/api/runs", { method: "POST", body: form })).json();
    await refreshRuns();
    selectRun(run.id);
  } catch (error) {
    $("#form-error").textContent = error.message;
  }
}

function drawFitness() {
  const best = ui.history.map((g) => [g.generation, g.best_cm_s === null ? NaN : g.best_cm_s]);
  const mean = ui.history.map((g) => [g.generation, g.mean_cm_s === null ? NaN : g.mean_cm_s]);
  drawLineChart($("#fitness-chart"), [
    { name: "best so far", cls: "best", points: best },
    { name: "generation mean", cls: "mean", points: mean },
  ], { xLabel: "generation", yLabel: "speed (cm/s)" });
}

async function showDetail(runId) {
  const run = await (await api(`/api/runs/${runId}`)).json();
  if (runId !== ui.selected) return;
  $("#run-id").textContent = run.id;
  $("#run-status").textContent = run.status;
  $("#run-status").className = `badge ${run.status}`;
  const wall = run.timings.wall_s ? `${run.timings.wall_s.toFixed(1)} s` : "–";
  $("#run-summary").textContent = `${run.robot} · ${run.optimizer} · population ${run.population} · generation ` +
    `${run.generation}/${run.generations} · ${run.evaluations} evaluations · best ${fmt(run.best_speed_cm_s)} cm/s · ` +
    `mean ${fmt(run.mean_speed_cm_s)} cm/s · wall ${wall}` + (run.error ? ` · error: ${run.error}` : "");
  const final = ["done", "failed", "cancelled"].includes(run.status);
  $("#cancel").disabled = final;
  $("#download-gait").disabled = run.generation === 0;
  $("#download-frequency").disabled = run.generation === 0;
}

async function showBest(runId) {
  let best;
  try {
    best = await (await api(`/api/runs/${runId}/best`)).json();
  } catch (error) {
    if (error.status === 404) {
      $("#best-table tbody").replaceChildren();
      drawTrajectory($("#trajectory-chart"), null);
      clearReplay("The best gait is replayed here once a generation is done.");
      return;
    }
    throw error;
  }
  if (runId !== ui.selected) return;
  const rows = best.rows.map(([id, amplitude, offset, phase]) => {
    const row = document.createElement("tr");
    for (const [text, cls] of [[String(id), ""], [fmt(amplitude), "num"], [fmt(offset), "num"], [fmt(phase), "num"]]) {
      const cell = document.createElement("td");
      cell.textContent = text;
      cell.className = cls;
      row.append(cell);
    }
    return row;
  });
  $("#best-table tbody").replaceChildren(...rows);
  $("#best-frequency").textContent = `frequency ${fmt(best.frequency_hz, 3)} Hz · speed ${fmt(best.speed_cm_s)} cm/s (generation ${best.generation})`;
  drawTrajectory($("#trajectory-chart"), best.trajectory);
  await showReplay(runId, best);
}

function clearReplay(message) {
  if (ui.viewer) ui.viewer.dispose();
  ui.viewer = null;
  ui.replayKey = null;
  $("#replay").replaceChildren();
  $("#replay-note").textContent = "";
  $("#replay-empty").textContent = message;
  $("#replay-empty").hidden = false;
}

// The best gait in 3-D (recorded by the service when the best changed); remounted only
// when the best gait changes.
async function showReplay(runId, best) {
  if (!best.has_replay) {
    clearReplay("No 3-D replay of the best gait yet.");
    return;
  }
  const key = `${runId}/${best.generation}/${best.speed_cm_s}`;
  if (ui.replayKey === key) return;
  ui.replayKey = key;
  const data = await (await api(`/api/runs/${runId}/replay`)).json();
  if (runId !== ui.selected || ui.replayKey !== key) return;
  if (ui.viewer) ui.viewer.dispose();
  $("#replay-empty").hidden = true;
  ui.viewer = HormodularViewer.mount($("#replay"), data);
  $("#replay-note").textContent = `· ${fmt(best.speed_cm_s)} cm/s, generation ${best.generation}`;
}

// Server-sent events read through fetch, so that the Authorization header can be sent
// (EventSource cannot set headers).
async function followEvents(runId, controller) {
  const after = ui.history.length ? ui.history.at(-1).generation : 0;
  const response = await api(`/api/runs/${runId}/events`, {
    signal: controller.signal, headers: { "Last-Event-ID": String(after) },
  });
  const reader = response.body.pipeThrough(new TextDecoderStream()).getReader();
  let buffer = "";
  for (;;) {
    const { value, done } = await reader.read();
    if (done) break;
    buffer += value.replace(/\r\n/g, "\n");
    let end;
    while ((end = buffer.indexOf("\n\n")) >= 0) {
      const block = buffer.slice(0, end);
      buffer = buffer.slice(end + 2);
      const message = { event: "message", data: "" };
      for (const line of block.split("\n")) {
        if (line.startsWith(":")) continue;
        const colon = line.indexOf(":");
        const field = colon < 0 ? line : line.slice(0, colon);
        const text = colon < 0 ? "" : line.slice(colon + 1).replace(/^ /, "");
        if (field === "event") message.event = text;
        if (field === "data") message.data += text;
      }
      if (runId !== ui.selected) return;
      if (message.event === "generation") {
        ui.history.push(JSON.parse(message.data));
        drawFitness();
        await Promise.all([showDetail(runId), showBest(runId)]);
      } else if (message.event === "end") {
        await showDetail(runId);
        await Promise.all([refreshRuns(), refreshHealth()]);
        return;
      }
    }
  }
}

async function selectRun(runId) {
  if (ui.stream) ui.stream.abort();
  ui.selected = runId;
  ui.history = [];
  clearReplay("The best gait is replayed here once a generation is done.");
  $("#empty").hidden = true;
  $("#run").hidden = false;
  document.querySelectorAll("#runs tbody tr").forEach((row) => {
    row.className = row.dataset.runId === runId ? "selected" : "";
  });
  ui.history = await (await api(`/api/runs/${runId}/history`)).json();
  drawFitness();
  await Promise.all([showDetail(runId), showBest(runId)]);
  const controller = new AbortController();
  ui.stream = controller;
  followEvents(runId, controller).catch((error) => {
    if (error.name !== "AbortError") console.warn("event stream:", error);
  });
}

async function download(kind) {
  const runId = ui.selected;
  const text = await (await api(`/api/runs/${runId}/${kind}`)).text();
  const link = document.createElement("a");
  link.href = URL.createObjectURL(new Blob([text], { type: "text/plain" }));
  link.download = `${runId}-${kind === "frequency" ? "frequency" : "gait-table"}.txt`;
  document.body.append(link);
  link.click();
  link.remove();
  setTimeout(() => URL.revokeObjectURL(link.href), 10000);
}

async function cancelRun() {
  try {
    await api(`/api/runs/${ui.selected}/cancel`, { method: "POST" });
  } catch (error) {
    $("#run-summary").textContent = error.message;
  }
  await showDetail(ui.selected);
  await refreshRuns();
}

function start() {
  $("#new-run").addEventListener("submit", createRun);
  $("#cancel").addEventListener("click", cancelRun);
  $("#download-gait").addEventListener("click", () => download("gait-table"));
  $("#download-frequency").addEventListener("click", () => download("frequency"));
  $("#token-form").addEventListener("submit", (event) => {
    event.preventDefault();
    ui.token = $("#token").value;
    sessionStorage.setItem("hormodular-token", ui.token);
    $("#token-form").hidden = true;
    loadRobots();
    refreshHealth();
    refreshRuns();
  });
  loadRobots();
  refreshHealth();
  refreshRuns();
  setInterval(refreshRuns, 2000);
  setInterval(refreshHealth, 5000);
}

start();
