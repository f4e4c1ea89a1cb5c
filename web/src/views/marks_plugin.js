// A Chart.js plugin of the dashboard's mission plot: a dashed vertical line at each mark (reset,
// restarted hold, fault, drill; mission_marks.js) with a short label at the top. Options:
// chart.options.plugins.missionMarks = {marks: [{t, kind, text}], colors: {kind: css colour}}.

const SHORT = { reset: "reset", restart: "restart", fault: "fault", drill: "drill" };

export const marksPlugin = {
  id: "missionMarks",
  afterDatasetsDraw(chart, _args, options) {
    const marks = options?.marks ?? [];
    const x = chart.scales.x;
    const area = chart.chartArea;
    if (!marks.length || !x || !area) return;
    const ctx = chart.ctx;
    ctx.save();
    ctx.font = "12px system-ui, sans-serif";
    ctx.textBaseline = "top";
    marks.forEach((m, i) => {
      const px = x.getPixelForValue(m.t);
      if (!(px >= area.left && px <= area.right)) return;
      ctx.strokeStyle = ctx.fillStyle = options.colors?.[m.kind] ?? "#555";
      ctx.setLineDash([4, 3]);
      ctx.beginPath();
      ctx.moveTo(px, area.top);
      ctx.lineTo(px, area.bottom);
      ctx.stroke();
      ctx.setLineDash([]);
      ctx.fillText(SHORT[m.kind] ?? m.kind, px + 3, area.top + 2 + (i % 3) * 13); // staggered: marks close together stay readable
    });
    ctx.restore();
  },
};
