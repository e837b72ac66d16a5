// shearlab grains: scanner image -> grains -> PSD and sphericity (issue #6, docs/grains.md).
#include <iostream>

#include "analysis/grains/grains_commands.h"
#include "cli/commands.h"
#include "cli/out_dir.h"

namespace shearlab::cli {

namespace {

void register_analyze(CLI::App& grains) {
  auto req = std::make_shared<grains::AnalyzeRequest>();
  auto threshold = std::make_shared<double>(0);
  auto* cmd = grains.add_subcommand(
      "analyze", "Segment a scan (HSV saturation, watershed) and measure every grain");
  cmd->add_option("image", req->image, "Scanned image (PNG, JPEG, TIFF, BMP)")->required();
  cmd->add_option("--dpi", req->options.dpi, "Scan resolution in dots per inch")->required();
  cmd->add_option("--out", req->out_dir, "Output folder")->capture_default_str();
  auto* thr = cmd->add_option("--threshold", *threshold,
                              "Saturation threshold in (0, 1) (default: Otsu's)");
  cmd->add_option("--psd-diameter", req->psd_diameter,
                  "Size of the PSD: feret_min (sieve-like) or equivalent")
      ->capture_default_str();
  cmd->add_option("--correlation", req->options.correlation,
                  "True-sphericity correlation S = f(S_P): synthetic_convex_v1 or identity")
      ->capture_default_str();
  cmd->add_option("--min-diameter", req->options.min_diameter_px,
                  "Grains with a smaller equivalent diameter (px) are excluded")
      ->capture_default_str();
  cmd->add_option("--blur", req->options.blur_sigma_px, "Gaussian smoothing sigma (px)")
      ->capture_default_str();
  cmd->add_option("--outline-blur", req->options.outline_blur_sigma_px,
                  "Gaussian smoothing sigma (px) of the colour contrast the outlines follow")
      ->capture_default_str();
  cmd->add_option("--opening", req->options.opening_radius_px,
                  "Radius of the morphological opening (px)")
      ->capture_default_str();
  cmd->add_option("--min-contrast", req->options.min_contrast,
                  "Least saturation gap between grains and background")
      ->capture_default_str();
  cmd->add_option("--marker-h", req->options.markers.h_px,
                  "Least dynamic (px) of a distance-transform maximum to seed its own grain")
      ->capture_default_str();
  cmd->add_option("--marker-h-relative", req->options.markers.h_relative,
                  "Least dynamic as a fraction of the maximum's height")
      ->capture_default_str();
  cmd->callback([req, threshold, thr] {
    check_out_dir(req->out_dir.string());
    if (thr->count() > 0) req->options.saturation_threshold = *threshold;
    const auto r = grains::analyze_image_file(*req);
    std::cout << r.measured << " grains measured, " << r.touches_border
              << " excluded touching the border, " << r.too_small << " excluded too small\n"
              << "saturation threshold " << r.threshold << ", d50 " << r.d50_mm
              << " mm, mean sphericity " << r.mean_sphericity << "\n"
              << "plots: " << r.plots << "\n";
    for (const auto& f : r.files) std::cout << "wrote " << f.string() << "\n";
  });
}

void register_synth(CLI::App& grains) {
  auto o = std::make_shared<grains::SynthOptions>();
  auto image = std::make_shared<std::string>("synthetic_scan.png");
  auto truth = std::make_shared<std::string>();
  auto* cmd = grains.add_subcommand(
      "synth", "Write a synthetic scanner-like image of known grains and its ground truth CSV");
  cmd->add_option("--image", *image, "Output image (PNG)")->capture_default_str();
  cmd->add_option("--truth", *truth, "Ground-truth CSV (default: the image name with .csv)");
  cmd->add_option("--width", o->width_px, "Image width (px)")->capture_default_str();
  cmd->add_option("--height", o->height_px, "Image height (px)")->capture_default_str();
  cmd->add_option("--grains", o->n_grains, "Grains to place (fewer if they do not fit)")
      ->capture_default_str();
  cmd->add_option("--dpi", o->dpi, "Resolution of the synthetic scan")->capture_default_str();
  cmd->add_option("--d-min", o->d_min_mm, "Smallest equivalent diameter (mm)")
      ->capture_default_str();
  cmd->add_option("--d-max", o->d_max_mm, "Largest equivalent diameter (mm)")
      ->capture_default_str();
  cmd->add_option("--cluster-fraction", o->cluster_fraction,
                  "Chance that a placement is a cluster of touching grains")
      ->capture_default_str();
  cmd->add_option("--max-cluster", o->max_cluster, "Largest cluster (2..5)")->capture_default_str();
  cmd->add_option("--ellipse-fraction", o->ellipse_fraction, "Share of elliptic grains")
      ->capture_default_str();
  cmd->add_option("--border-grains", o->border_grains, "Grains cut by the image border")
      ->capture_default_str();
  cmd->add_option("--noise", o->noise_sigma, "Sensor noise sigma (8-bit levels)")
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "Random seed")->capture_default_str();
  cmd->callback([o, image, truth] {
    std::filesystem::path csv = truth->empty()
                                    ? std::filesystem::path(*image).replace_extension(".csv")
                                    : std::filesystem::path(*truth);
    check_out_file(*image, "--image");
    check_out_file(csv.string(), "--truth");
    const int n = grains::write_synthetic_scan(*o, *image, csv);
    std::cout << "wrote " << *image << " (" << n << " grains, " << o->dpi << " dpi) and "
              << csv.string() << "\n";
  });
}

void register_fit_correlation(CLI::App& grains) {
  auto r = std::make_shared<grains::FitCorrelationRequest>();
  auto* cmd = grains.add_subcommand(
      "fit-correlation",
      "Derive the S = f(S_P) correlation from seeded synthetic 3D grains (docs/grains.md)");
  cmd->add_option("--out", r->out_dir, "Output folder")->capture_default_str();
  cmd->add_option("--seed", r->seed, "Random seed")->capture_default_str();
  cmd->add_option("--ellipsoids", r->ellipsoids, "Synthetic ellipsoids")->capture_default_str();
  cmd->add_option("--polyhedra", r->polyhedra, "Synthetic convex polyhedra")->capture_default_str();
  cmd->add_option("--projections", r->projections, "Random projections per grain")
      ->capture_default_str();
  cmd->callback([r] {
    check_out_dir(r->out_dir.string());
    const auto rep = grains::fit_correlation(*r);
    std::cout.precision(10);
    std::cout << "S = 1 - alpha (1 - S_P)^beta: alpha = " << rep.alpha << ", beta = " << rep.beta
              << "\n"
              << rep.n << " samples, rms residual " << rep.rms << ", R^2 " << rep.r_squared
              << "\nplots: " << rep.plots << "\n";
    for (const auto& f : rep.files) std::cout << "wrote " << f.string() << "\n";
  });
}

void register_perimeter_check(CLI::App& grains) {
  auto* cmd = grains.add_subcommand(
      "perimeter-check", "Print the perimeter error against analytic shapes (Markdown table)");
  cmd->callback([] { std::cout << grains::perimeter_check_table(); });
}

}  // namespace

void register_grains(CLI::App& app, Context&) {
  auto* cmd = app.add_subcommand("grains", "Grain image analysis: PSD and sphericity from a scan");
  cmd->require_subcommand(1);
  register_analyze(*cmd);
  register_synth(*cmd);
  register_fit_correlation(*cmd);
  register_perimeter_check(*cmd);
}

}  // namespace shearlab::cli
