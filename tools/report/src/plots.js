// The report's plots, drawn with uPlot from the plot specifications in the report data
// (include/cimpc/io/report.hpp): axes with units, ticks, grid, a live legend, drag to zoom
// (double-click resets), bands for disturbances, and for time plots a cursor line at the
// replay's time, a hover cursor shared by all time plots, a shared zoom, and click to seek.
import uPlot from 'uplot';

const PALETTE = ['#1f77b4', '#d62728', '#2ca02c', '#ff7f0e', '#9467bd', '#8c564b', '#e377c2',
  '#7f7f7f', '#bcbd22', '#17becf'];

function seriesOptions(s, i) {
  const color = s.color || PALETTE[i % PALETTE.length];
  const o = { label: s.label, stroke: color, width: s.width || 1.5, spanGaps: false };
  if (s.dash) o.dash = s.dash;
  if (s.points_only) {
    o.paths = () => null;
    o.points = { show: true, size: s.point_size || 7, stroke: color, fill: color };
  } else {
    o.points = { show: false };
  }
  if (s.step) o.paths = uPlot.paths.stepped({ align: 1 });
  if (s.hidden) o.show = false;
  return o;
}

function bandsPlugin(bands) {
  return {
    hooks: {
      drawAxes: [(u) => {
        const ctx = u.ctx, top = u.bbox.top, height = u.bbox.height;
        ctx.save();
        for (const b of bands) {
          const x0 = u.valToPos(b.t0, 'x', true), x1 = u.valToPos(b.t1, 'x', true);
          ctx.fillStyle = b.color || 'rgba(217, 72, 15, 0.14)';
          ctx.fillRect(x0, top, Math.max(2, x1 - x0), height);
          if (b.label) {
            ctx.fillStyle = '#a33a0c';
            ctx.font = `${Math.round(10 * uPlot.pxRatio)}px sans-serif`;
            ctx.fillText(b.label, x0 + 3 * uPlot.pxRatio, top + 12 * uPlot.pxRatio);
          }
        }
        ctx.restore();
      }],
    },
  };
}

/// Builds every plot of `specs` into `container`. Time plots all show timeRange = [t0, t1]
/// (the replay's span) at first and zoom together; onSeek(t) is called when a time plot is
/// clicked (without dragging). Returns { plots, setTime(t), resize() }.
export function createPlots(container, specs, onSeek, timeRange) {
  const plots = [];
  const timePlots = [];
  let syncingZoom = false;
  let currentTime = null;
  const width = () => Math.max(300, container.clientWidth - 30);

  for (const spec of specs) {
    const box = document.createElement('div');
    box.className = 'cimpc-plot';
    box.dataset.plotId = spec.id;
    let points = 0;
    for (const s of spec.series) for (const v of s.values) if (v !== null && Number.isFinite(v)) ++points;
    box.dataset.points = String(points);
    container.appendChild(box);

    const yAxis = { label: spec.y_label, size: 60, grid: { stroke: '#e6e9ef' }, ticks: { stroke: '#c9ced8' } };
    const yScale = {};
    if (spec.log_y) {
      // decades only: a label and a grid line per power of ten (at most ~6), as 1e-3
      yScale.distr = 3;
      yAxis.splits = (u, axisIdx, min, max) => {
        const lo = Math.floor(Math.log10(min)), hi = Math.ceil(Math.log10(max));
        const step = Math.max(1, Math.ceil((hi - lo) / 6));
        const out = [];
        for (let e = lo; e <= hi; e += step) out.push(Math.pow(10, e));
        return out;
      };
      yAxis.values = (u, splits) => splits.map((v) => (v == null ? '' : v >= 0.01 && v < 1e4 ? String(+v.toPrecision(3)) : v.toExponential(0)));
    }
    if (spec.rows) {
      // a contact schedule: one row per name at y = its index
      const n = spec.rows.length;
      yScale.range = () => [-0.6, n - 0.4];
      yAxis.splits = () => spec.rows.map((_, i) => i);
      yAxis.values = (u, splits) => splits.map((i) => spec.rows[i] || '');
      yAxis.size = 110;
      yAxis.grid = { show: false };
    } else if (spec.y_range) {
      yScale.range = () => spec.y_range;
    }
    const opts = {
      title: spec.title,
      width: width(),
      height: spec.height || (spec.rows ? 40 + 22 * spec.rows.length : 220),
      scales: { x: { time: false }, y: yScale },
      axes: [
        { label: spec.x_label, grid: { stroke: '#e6e9ef' }, ticks: { stroke: '#c9ced8' } },
        yAxis,
      ],
      series: [{ label: spec.x_label }].concat(spec.series.map(seriesOptions)),
      legend: { live: true },
      cursor: spec.time_axis ? { sync: { key: 'cimpc-time', setSeries: false }, drag: { x: true, y: false } }
        : { drag: { x: true, y: false } },
      plugins: spec.bands && spec.bands.length ? [bandsPlugin(spec.bands)] : [],
      hooks: {},
    };
    if (spec.time_axis) {
      // one zoom for every time plot
      opts.hooks.setScale = [(u, key) => {
        if (key !== 'x' || syncingZoom) return;
        syncingZoom = true;
        const { min, max } = u.scales.x;
        for (const p of timePlots) if (p.u !== u) p.u.setScale('x', { min, max });
        syncingZoom = false;
        if (currentTime !== null) setTime(currentTime);
      }];
    }
    const data = [spec.xs].concat(spec.series.map((s) => s.values));
    const u = new uPlot(opts, data, box);
    const entry = { id: spec.id, spec, u, box, points };
    plots.push(entry);
    if (spec.time_axis) {
      const now = document.createElement('div');
      now.className = 'cimpc-now';
      u.over.appendChild(now);
      entry.now = now;
      timePlots.push(entry);
      // a click (not a drag-zoom) seeks the replay to the time under the pointer
      let down = null;
      u.over.addEventListener('mousedown', (e) => { down = [e.clientX, e.clientY]; });
      u.over.addEventListener('click', (e) => {
        if (down && Math.hypot(e.clientX - down[0], e.clientY - down[1]) > 4) return;
        const rect = u.over.getBoundingClientRect();
        onSeek(u.posToVal(e.clientX - rect.left, 'x'));
      });
    }
  }

  function setTime(t) {
    currentTime = t;
    for (const p of timePlots) {
      const { min, max } = p.u.scales.x;
      const inside = t >= min && t <= max;
      p.now.style.display = inside ? '' : 'none';
      if (inside) p.now.style.left = `${p.u.valToPos(t, 'x')}px`;
    }
  }
  function resize() {
    for (const p of plots) p.u.setSize({ width: width(), height: p.u.height });
    if (currentTime !== null) setTime(currentTime);
  }
  return { plots, setTime, resize };
}
