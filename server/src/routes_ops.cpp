// Operations: liveness, readiness and Prometheus metrics.
#include "router.hpp"

namespace voxel::server {

void add_ops_routes(Router& router) {
  ServerContext& ctx = router.context();
  // Alive as long as the process answers at all.
  router.get("/healthz", "/healthz", [&ctx](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    res.set_content(nlohmann::json{{"status", "ok"}, {"instance", ctx.instance}}.dump() + "\n", "application/json");
  });
  // Ready while accepting traffic; 503 while starting or draining, so balancers stop sending.
  router.get("/readyz", "/readyz", [&ctx](const httplib::Request&, httplib::Response& res) {
    // Not ready either when the datasets folder has vanished or cannot be read: this replica
    // would answer 404 for every dataset.
    const std::string problem = ctx.ready.load() ? ctx.catalog->folder_problem() : "draining or starting";
    const bool ready = problem.empty();
    res.status = ready ? 200 : 503;
    res.set_header("Cache-Control", "no-store");
    nlohmann::json body = {{"status", ready ? "ready" : "not ready"}, {"instance", ctx.instance}};
    if (!ready) body["reason"] = problem;
    res.set_content(body.dump() + "\n", "application/json");
  });
  router.get("/metrics", "/metrics", [&ctx](const httplib::Request&, httplib::Response& res) {
    GaugeValues g;
    g.renders_running = ctx.gate.running();
    g.renders_waiting = ctx.gate.waiting() + ctx.interactive.waiting() + ctx.heavy.waiting();
    g.ready = ctx.ready.load();
    g.cache = ctx.cache->stats();
    g.tiles_read = tile_source_counts();
    res.set_header("Cache-Control", "no-store");
    res.set_content(ctx.metrics.prometheus_text(g), "text/plain; version=0.0.4; charset=utf-8");
  });
}

}  // namespace voxel::server
