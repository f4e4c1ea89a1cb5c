// What the dashboard's pages put on `window` for each other and for the browser tests: Chart.js (a
// classic script, web/vendor), the replay's prefetch (replay_prefetch.js, before the modules load),
// and the hooks the tests read (main.js, replay_page.js).
interface Window {
  Chart: any;
  floatStation: any;
  replayPrefetch: any;
  floatReplay: any;
}
