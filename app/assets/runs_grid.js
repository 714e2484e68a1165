/* The Runs grid ticks the runs its address named (?runs=a,b; app/pages/runs.py passes them in)
 * as their rows arrive: a grid of the infinite row model holds only the rows of the blocks it
 * has loaded, so on each "modelUpdated" (a block came in) the still pending ids whose rows are
 * there are ticked and leave the pending set.  A row the user unticks is not ticked again. */
var dagfuncs = (window.dashAgGridFunctions = window.dashAgGridFunctions || {});

dagfuncs.tickRunsFromAddress = function (params, runs) {
    const api = params.api;
    if (!api.__pendingTicks) api.__pendingTicks = new Set(runs.split(',').filter(Boolean));
    const pending = api.__pendingTicks;
    if (!pending.size) return;
    api.forEachNode((node) => {
        if (node.id && pending.has(node.id)) {
            pending.delete(node.id);
            node.setSelected(true);
        }
    });
};
