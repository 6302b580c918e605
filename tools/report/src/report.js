// The run report: header (title, outcome, key numbers), the 3-D replay with its controls, and
// the plots, all driven by one time. The data block is written by include/cimpc/io/report.hpp.
// Test hooks: <body data-ready="true"> once everything is drawn ("error" with data-error on
// failure), data-frame = the frame shown, data-plots = the number of plots; window.cimpcReport
// exposes seek(t) and time(). URL query: ?t=SECONDS, ?paused, ?speed=X.
import css from './report.css';
import uplotCss from 'uplot/dist/uPlot.min.css';
import { createReplay } from './replay3d.js';
import { createPlots } from './plots.js';

function element(tag, attrs, parent) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (k === 'text') e.textContent = v;
    else e.setAttribute(k, v);
  }
  if (parent) parent.appendChild(e);
  return e;
}

function buildLayout(D) {
  const style = element('style', { text: uplotCss + '\n' + css }, document.head);
  style.id = 'cimpc-style';
  const root = element('div', { id: 'cimpc-report' }, document.body);
  const left = element('div', { id: 'cimpc-left' }, root);
  const header = element('div', { id: 'cimpc-header' }, left);
  element('h1', { text: D.title }, header);
  const sub = element('div', { id: 'cimpc-subtitle', text: D.subtitle || '' }, header);
  if (D.failed) sub.classList.add('fell');
  if (D.summary && D.summary.length) {
    const table = element('table', { id: 'cimpc-summary' }, header);
    // two label/value pairs per row
    for (let i = 0; i < D.summary.length; i += 2) {
      const tr = element('tr', {}, table);
      for (const [label, value] of D.summary.slice(i, i + 2)) {
        element('td', { text: label }, tr);
        element('td', { text: value }, tr);
      }
    }
  }
  element('div', { id: 'cimpc-help',
    text: 'replay: drag orbit, right-drag pan, wheel zoom, space play/pause, arrows step. '
      + 'plots: drag to zoom, double-click to reset, click to seek.' }, header);
  element('div', { id: 'cimpc-error' }, header);
  const view = element('div', { id: 'cimpc-view' }, left);
  const controls = element('div', { id: 'cimpc-controls' }, left);
  controls.innerHTML =
    '<button id="cimpc-play" type="button">Pause</button>'
    + '<input id="cimpc-slider" type="range" min="0" max="0" step="1" value="0" aria-label="time">'
    + '<span id="cimpc-time"></span>'
    + '<label>speed <select id="cimpc-speed">'
    + ['0.1', '0.25', '0.5', '1', '2', '4'].map((s) => `<option value="${s}"${s === '1' ? ' selected' : ''}>${s}x</option>`).join('')
    + '</select></label>'
    + '<label><input id="cimpc-follow" type="checkbox" checked> follow</label>';
  const plots = element('div', { id: 'cimpc-plots' }, root);
  return { view, plots };
}

export function startReport() {
  const body = document.body;
  try {
    const D = JSON.parse(document.getElementById('cimpc-report-data').textContent);
    document.title = D.title;
    const { view, plots: plotBox } = buildLayout(D);
    const frames = D.replay.frames, nf = frames.length;
    if (!nf) throw new Error('the report has no replay frames');
    const times = frames.map((f) => f.t);
    const tStart = times[0], tEnd = times[nf - 1];
    body.dataset.frames = String(nf);

    const replay = createReplay(view, D.replay);
    let time = tStart, current = -1;
    const plots = createPlots(plotBox, D.plots || [], (t) => seek(t, true), [tStart, tEnd]);
    body.dataset.plots = String(plots.plots.length);
    if (D.plots_hint) element('p', { class: 'cimpc-hint', text: D.plots_hint }, plotBox);

    const slider = document.getElementById('cimpc-slider'), playBtn = document.getElementById('cimpc-play');
    const timeLabel = document.getElementById('cimpc-time'), speedSel = document.getElementById('cimpc-speed');
    const followBox = document.getElementById('cimpc-follow');
    slider.max = String(nf - 1);

    // the frame nearest to t (frame times ascend)
    function frameAt(t) {
      let lo = 0, hi = nf - 1;
      while (hi - lo > 1) {
        const mid = (lo + hi) >> 1;
        if (times[mid] <= t) lo = mid; else hi = mid;
      }
      return Math.abs(times[hi] - t) < Math.abs(t - times[lo]) ? hi : lo;
    }
    function draw() {
      const k = frameAt(time);
      if (k !== current) {
        current = k;
        replay.show(k);
        slider.value = String(k);
        body.dataset.frame = String(k);
        timeLabel.textContent = `t = ${times[k].toFixed(2)} / ${tEnd.toFixed(2)} s`;
      }
      plots.setTime(time);
      replay.render(followBox.checked);
    }
    const params = new URLSearchParams(window.location.search);
    let playing = !params.has('paused') && nf > 1;
    function setPlaying(on) {
      playing = on;
      if (on && time >= tEnd) time = tStart;
      playBtn.textContent = on ? 'Pause' : 'Play';
    }
    function seek(t, pause) {
      time = Math.min(Math.max(Number.isFinite(t) ? t : tStart, tStart), tEnd);
      if (pause) setPlaying(false);
      draw();
    }
    if (params.has('t')) time = Math.min(Math.max(parseFloat(params.get('t')) || tStart, tStart), tEnd);
    if (params.has('speed')) speedSel.value = params.get('speed');

    playBtn.addEventListener('click', () => setPlaying(!playing));
    slider.addEventListener('input', () => seek(times[parseInt(slider.value, 10)], true));
    window.addEventListener('keydown', (e) => {
      if (e.target && e.target.tagName === 'SELECT') return;
      if (e.code === 'Space') { setPlaying(!playing); e.preventDefault(); }
      else if (e.code === 'ArrowRight' || e.code === 'ArrowLeft') {
        const k = Math.min(Math.max(frameAt(time) + (e.code === 'ArrowRight' ? 1 : -1), 0), nf - 1);
        seek(times[k], true);
        e.preventDefault();
      }
    });
    window.addEventListener('resize', () => { replay.resize(); plots.resize(); draw(); });
    setPlaying(playing);
    draw();
    window.cimpcReport = { seek: (t) => seek(t, true), time: () => time, frameTimes: times,
      plots: plots.plots.map((p) => ({ id: p.id, points: p.points, timeAxis: !!p.spec.time_axis })) };
    window.cimpcReportReady = true;
    body.dataset.ready = 'true';
    let last = performance.now();
    function loop(now) {
      const dt = Math.min(0.1, (now - last) / 1000);
      last = now;
      if (playing) {
        time += dt * parseFloat(speedSel.value);
        if (time >= tEnd) { time = tEnd; setPlaying(false); }
      }
      draw();  // also while paused: the camera may have been dragged
      requestAnimationFrame(loop);
    }
    requestAnimationFrame(loop);
  } catch (e) {
    body.dataset.ready = 'error';
    body.dataset.error = String(e && e.message ? e.message : e);
    const box = document.getElementById('cimpc-error') || element('pre', {}, body);
    box.textContent = 'report failed: ' + body.dataset.error;
    window.cimpcReportReady = false;
    console.error(e);
  }
}
