/* Evaluate plotly.js in browser idle time once the first page has settled, so that the first
 * page with a plot does not pay for compiling it (dcc.Graph uses window.Plotly when it is
 * defined).  Settled: no Dash request in flight and no change in the page for QUIET_MS.  While
 * the bundle loads, window.Plotly is a promise of it: dcc.Graph's loader (Promise.resolve of
 * window.Plotly) then waits for this load instead of starting a second one. */
(function () {
    const QUIET_MS = 300;
    let pending = 0;
    let timer = null;
    let started = false;
    let observer = null;
    const fetchOriginal = window.fetch;

    function load() {
        if (started || window.Plotly || !window._dashPlotlyJSURL) return;
        started = true;
        if (observer) observer.disconnect();
        window.Plotly = new Promise((resolve, reject) => {
            const element = document.createElement('script');
            element.src = window._dashPlotlyJSURL;
            element.async = true;
            element.onload = resolve;
            element.onerror = (error) => {
                delete window.Plotly;
                reject(error);
            };
            document.body.appendChild(element);
        });
        window.Plotly.catch(() => {});
    }

    function settleLater() {
        clearTimeout(timer);
        if (started || pending > 0) return;
        timer = setTimeout(() => {
            if (pending === 0) requestIdleCallback(load, {timeout: 2000});
        }, QUIET_MS);
    }

    window.fetch = function (...args) {
        pending += 1;
        clearTimeout(timer);
        return fetchOriginal.apply(this, args).finally(() => {
            pending -= 1;
            settleLater();
        });
    };
    window.addEventListener('load', () => {
        observer = new MutationObserver(settleLater);
        observer.observe(document.body, {childList: true, subtree: true});
        settleLater();
    });
})();
