// Interactive charts of the wedgeshift reports (io/report_charts.cc inlines this file after
// dygraphs, Debian libjs-dygraphs): one dygraph per panel from the JSON in #report-data, zoom
// (drag) and pan (shift+drag) in time (or the panels' common x, panel.xlabel), values under the cursor, runs toggled by the check boxes
// of the run list, all panels zoomed together (dygraphs' synchronizer). The inline SVG stays in
// the page and shows when scripts do not run; html.charts hides it once the charts are drawn.
//
// Markers for tests and tools: <html data-charts="N" data-default-window="t0,t1">, every chart
// <div data-drawn="1" data-window="t0,t1" data-ink="pixels of series colour">, and
// <html data-js-errors="n"> when a script error happened. window.wedgeshiftZoom(t0, t1) zooms
// the first chart (the others follow); file://report.html#zoom=t0,t1 does it on load.
(function () {
  'use strict';
  var root = document.documentElement;
  var errors = 0;
  window.addEventListener('error', function () {
    root.setAttribute('data-js-errors', String(++errors));
  });

  function dashes(text) {
    return text ? text.split(' ').map(Number) : null;
  }

  // Pixels of a saturated (series) colour: the grid and the axes are grey, so a chart whose
  // lines did not draw counts 0.
  function ink(box) {
    var n = 0;
    box.querySelectorAll('canvas').forEach(function (c) {
      if (!c.width || !c.height) return;
      var d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      for (var i = 0; i < d.length; i += 4) {
        if (d[i + 3] < 128) continue;
        var hi = Math.max(d[i], d[i + 1], d[i + 2]), lo = Math.min(d[i], d[i + 1], d[i + 2]);
        if (hi - lo > 60) n++;
      }
    });
    return n;
  }

  // One row per sample of each series (time order, a series' own order kept at equal times:
  // event rows repeat a time); the other series are null there and connectSeparatedPoints
  // joins each series across them.
  function rowsOf(panel) {
    var rows = [], width = panel.series.length + 1;
    panel.series.forEach(function (s, j) {
      for (var i = 0; i < s.t.length; i++) {
        var r = new Array(width).fill(null);
        r[0] = s.t[i];
        r[j + 1] = s.y[i];
        rows.push(r);
      }
    });
    rows.sort(function (a, b) { return a[0] - b[0]; });  // stable (ES2019)
    return rows;
  }

  function fmt(v) {
    return v === null || v === undefined ? '' : String(+v.toPrecision(6));
  }

  function start() {
    var el = document.getElementById('report-data');
    if (!el || typeof Dygraph === 'undefined') return;  // the SVG stays
    var data = JSON.parse(el.textContent);
    var graphs = [];
    // Charts need their boxes laid out (html.charts shows them and hides the SVG); should a
    // chart fail, the SVG comes back.
    document.querySelectorAll('div.chart').forEach(function (box) {
      box.parentNode.classList.add('charted');  // its SVG hides (html.charts .charted>svg)
    });
    root.classList.add('charts');
    try {
      draw(data, graphs);
    } catch (e) {
      root.classList.remove('charts');
      throw e;
    }
    finish(data, graphs);
  }

  function draw(data, graphs) {
    data.panels.forEach(function (p, k) {
      var box = document.getElementById('chart-' + k);
      var series = {};
      p.series.forEach(function (s) { series[s.label] = {strokePattern: dashes(s.dash)}; });
      var g = new Dygraph(box, rowsOf(p), {
        labels: ['time_s'].concat(p.series.map(function (s) { return s.label; })),
        colors: p.series.map(function (s) { return s.colour; }),
        series: series,
        connectSeparatedPoints: true,
        title: p.title,
        ylabel: p.ylabel,
        xlabel: p.xlabel || 'time [s]',
        dateWindow: data.window,
        legend: 'always',
        labelsDiv: document.getElementById('legend-' + k),
        labelsSeparateLines: true,
        strokeWidth: 1.6,
        animatedZooms: false,
        axes: {
          x: {valueFormatter: function (v) { return p.xlabel ? p.xlabel + ' = ' + fmt(v) : 't = ' + fmt(v) + ' s'; }},
          y: {valueFormatter: fmt, axisLabelWidth: 60}
        },
        drawCallback: function (graph, initial) {
          box.setAttribute('data-window', graph.xAxisRange().join(','));
          if (initial) box.setAttribute('data-drawn', '1');
        }
      });
      box.setAttribute('data-ink', String(ink(box)));
      graphs.push(g);
    });
  }

  function finish(data, graphs) {
    if (graphs.length > 1 && Dygraph.synchronize)
      Dygraph.synchronize(graphs, {zoom: true, selection: true, range: false});

    // Run toggles: a check box in front of each run of the run list.
    document.querySelectorAll('ul.runs li[data-run-index]').forEach(function (li) {
      var run = Number(li.getAttribute('data-run-index'));
      var box = document.createElement('input');
      box.type = 'checkbox';
      box.checked = true;
      box.className = 'run-toggle';
      box.title = 'show this run in the charts';
      box.addEventListener('change', function () {
        data.panels.forEach(function (p, k) {
          p.series.forEach(function (s, j) {
            if (s.run === run) graphs[k].setVisibility(j, box.checked);
          });
        });
      });
      li.insertBefore(box, li.firstChild);
    });

    window.wedgeshiftCharts = graphs;
    window.wedgeshiftZoom = function (t0, t1) {
      graphs[0].updateOptions({dateWindow: t0 === null ? null : [t0, t1]});
    };
    var bar = document.getElementById('chart-controls');
    if (bar) {
      var add = function (text, action) {
        var b = document.createElement('button');
        b.type = 'button';
        b.textContent = text;
        b.addEventListener('click', action);
        bar.appendChild(b);
      };
      if (data.window)
        add('Shift window', function () { window.wedgeshiftZoom(data.window[0], data.window[1]); });
      add('Whole run', function () { window.wedgeshiftZoom(null); });
      bar.insertAdjacentText('beforeend', ' Drag to zoom, shift+drag to pan, double-click for ' +
                             'the whole run; the cursor shows the values.');
    }
    root.setAttribute('data-charts', String(graphs.length));
    root.setAttribute('data-default-window', graphs.length ? graphs[0].xAxisRange().join(',') : '');
    var m = /^#zoom=([^,]+),(.+)$/.exec(location.hash);
    if (m && graphs.length) window.wedgeshiftZoom(Number(m[1]), Number(m[2]));
  }

  if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', start);
  else start();
})();
