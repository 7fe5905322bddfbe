// PCA binding: the core's snapshot PCA on a numpy matrix, for benchmarks and analysis scripts.
#include "hyojo/model/pca.hpp"
#include "numpy_bridge.hpp"

namespace py = pybind11;
using namespace hyojo;
using namespace hyojo::bindings;

void bind_pca(py::module_& m) {
  m.def(
      "fit_pca",
      [](const CArray<float>& samples, int components, double variance) {
        if (samples.ndim() != 2) throw Error("fit_pca: samples must be a 2-D array (n, D)");
        auto x = view_rows(samples, samples.shape(1), "samples");
        Pca pca;
        {
          py::gil_scoped_release release;
          pca = fit_pca(x, PcaOptions{components, variance});
        }
        const py::ssize_t k = pca.basis.rows(), d = pca.basis.cols();
        py::dict out;
        out["mean"] = to_numpy(std::move(pca.mean), {d});
        out["basis"] = to_numpy(std::move(pca.basis), {k, d});
        out["variances"] = to_numpy(Eigen::VectorXd(pca.variances), {k});
        out["total_variance"] = pca.total_variance;
        return out;
      },
      py::arg("samples"), py::arg("components") = 0, py::arg("variance") = 0.98,
      "PCA of the rows of a float32 (n, D) array: mean, basis (K, D), variances, total_variance.");
}
