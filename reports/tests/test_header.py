"""The report header: the CPU (model name, family/model, vector ISA, cores) and each variant's code
path (the ISA path of octree-cpu with its kernel GFLOP/s, the OpenCL device)."""
import unittest

from fcv_report import cli


class Header(unittest.TestCase):
    def test_the_cpu_names_family_model_isa_and_cores(self):
        m = {"cpu": "AMD EPYC", "cpu_family": 25, "cpu_model": 1, "vector_isa": "avx2", "cores": 2}
        self.assertEqual(cli.cpu_description(m), "AMD EPYC (family 25, model 1; AVX2+FMA; 2 cores)")
        m.update(vector_isa="avx512", cpu_model=17, fcv_isa="scalar")
        self.assertEqual(cli.cpu_description(m), "AMD EPYC (family 25, model 17; AVX-512; FCV_ISA=scalar; 2 cores)")

    def test_an_old_file_names_the_model_only(self):
        self.assertEqual(cli.cpu_description({"cpu": "AMD EPYC"}), "AMD EPYC")
        self.assertEqual(cli.cpu_description({}), "?")

    def test_code_paths_per_variant_with_the_kernel_rate_and_without_fallbacks(self):
        recs = [{"variant": "octree-cpu", "code_path": "cpu: avx2+fma, 16 lanes",
                 "counters": {"kernel_gflop_per_s_per_core": 41.25}},
                {"variant": "octree-cpu", "code_path": "cpu: avx2+fma, 16 lanes",
                 "counters": {"kernel_gflop_per_s_per_core": 45.0}},
                {"variant": "octree-opencl", "code_path": "opencl: PoCL"},
                {"variant": "octree-opencl-half", "code_path": "cpu", "fallback": "no device"},
                {"variant": "reference"}]
        self.assertEqual(cli.code_paths(recs), [
            "octree-cpu: cpu: avx2+fma, 16 lanes, kernel 45.0 GFLOP/s per core (best record)",
            "octree-opencl: opencl: PoCL"])


if __name__ == "__main__":
    unittest.main()
