/* A second image button on every plot's toolbar: "Download plot as SVG", named as the PNG
 * button (the figure's toImageButtonOptions.filename, app.figures.graph_config).  plotly.js
 * is loaded on demand (assets/preload_plotly.js or dcc.Graph); its script's load event is
 * caught here, before any plot is drawn, to add the button to plotly's default config. */
(function () {
    let done = false;

    function svgButton(Plotly) {
        return {
            name: 'Download plot as SVG',
            title: 'Download plot as SVG',
            icon: Plotly.Icons.disk,
            click: (graph) => Plotly.downloadImage(graph, {
                format: 'svg',
                filename: (graph._context.toImageButtonOptions || {}).filename || 'figure',
            }),
        };
    }

    function configure() {
        const Plotly = window.Plotly;
        if (done || !Plotly || typeof Plotly.setPlotConfig !== 'function') return;
        done = true;
        Plotly.setPlotConfig({modeBarButtonsToAdd: [svgButton(Plotly)]});
    }

    document.addEventListener('load', (event) => {
        if (event.target && event.target.tagName === 'SCRIPT') configure();
    }, true);
    configure();
})();
