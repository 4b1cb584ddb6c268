/* cgal_jet.cpp: the CGAL peer (scripts/peers/, docs/peers.md).  CGAL 5.5's
 * Monge_via_jet_fitting on each vertex's two-ring, jet degree 2 and 3, Monge degree 2.
 *
 *   cgal_jet IN.off OUT.tsv TIMES.tsv
 *
 * IN.off: an OFF triangle mesh (as "harness export --format off" writes it).
 * OUT.tsv: header "vertex cgal_jet2_H ... cgal_jet3_nz", one row per vertex in the
 *   file's order, the columns harness eval --values reads (docs/eval.md):
 *   NAME_H NAME_K NAME_k1 NAME_k2 NAME_d1x NAME_d1y NAME_d1z NAME_nx NAME_ny NAME_nz
 *   for NAME = cgal_jet2, cgal_jet3.  "nan" where CGAL is not asked or fails (fewer
 *   points than the jet's (d+1)(d+2)/2 coefficients, or an exception).
 * TIMES.tsv: "name seconds vertices", the summed wall time of the library calls only
 *   (Monge_via_jet_fitting::operator() per vertex), steady_clock; reading the mesh,
 *   gathering the two-ring and writing are outside it.
 *
 *   cgal_jet IN.off OUT.tsv TIMES.tsv --subset STRIDE RUNS
 *
 * The timing mode of the side-by-side benchmark (scripts/peers/bench_peers.py,
 * docs/peers.md "Side by side in make bench"): after the one mesh load, RUNS passes
 * over the fixed subset of vertices 0, STRIDE, 2 STRIDE, ... (every STRIDE-th in the
 * file's order, so boundary vertices come in proportion), each pass fitting both
 * degrees at every subset vertex exactly as the full run does; the two-rings are
 * gathered once, before the passes, outside every timer.  OUT.tsv: as above, the
 * subset's values (every pass gives the same, which is checked) and "nan" at every
 * other vertex.  TIMES.tsv: "name run seconds cpu_seconds vertices stride", one row
 * per degree and pass: seconds timed as above (steady_clock around each operator()
 * call, summed), cpu_seconds the process's CPU time (CLOCK_PROCESS_CPUTIME_ID) of
 * the whole pass of that degree (the fits and the few conversions after each),
 * vertices the subset's size.  A fit's cost depends only on its point set, not on
 * how many other vertices are fitted, so the subset's time per vertex estimates the
 * full run's (measured against it: docs/peers.md).  STRIDE 1 times every vertex.
 *
 * The point set of vertex P is P plus every vertex within two edges of P (the
 * two-ring, as the harness's jet2/jet3, FIT_HOOD_RING2_CENTRE), in no particular
 * order (the least squares fit does not depend on it).
 *
 * Sign.  CGAL's Monge form at P is z = (k1 x^2 + k2 y^2)/2 + ... in the direct frame
 * (d1, d2, n), k1 >= k2, with n the fitted normal, oriented arbitrarily (from the PCA
 * of the points).  Two fixes, per vertex:
 *   1. orientation: comply_wrt_given_normal(m) with m the area-weighted normal of
 *      P's faces (sum of the face cross products; from the mesh's orientation only,
 *      never from the file's truth).  CGAL flips n, swaps d1 <-> d2 and negates the
 *      coefficients when n . m < 0.
 *   2. convention: the harness's curvature is positive where the surface bends away
 *      from the normal (docs/conventions.md: the unit sphere with outward normals
 *      has k = +1), i.e. z = -(k x^2)/2 in the frame of n, the opposite of CGAL's
 *      Monge coefficients.  So ours = (k1, k2) = (-cgal_k2, -cgal_k1), d1 = CGAL's
 *      minimal direction, n = CGAL's (complied) normal.
 * H = (k1 + k2)/2, K = k1 k2.                                                      */
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Monge_via_jet_fitting.h>

#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

typedef CGAL::Simple_cartesian<double> Kernel;
typedef Kernel::Point_3 Point;
typedef Kernel::Vector_3 Vector;
typedef CGAL::Monge_via_jet_fitting<Kernel> Fitter;
typedef Fitter::Monge_form Monge;

static void die(const std::string &msg)
{
    std::fprintf(stderr, "cgal_jet: %s\n", msg.c_str());
    std::exit(1);
}

/* OFF: "OFF", "nv nf ne", nv lines x y z, nf lines "3 a b c"; # comments. */
static void read_off(const char *path, std::vector<Point> &p, std::vector<int> &f)
{
    std::ifstream in(path);
    if (!in) die(std::string(path) + ": cannot open");
    std::string tok, all, line;
    while (std::getline(in, line)) {
        size_t c = line.find('#');
        if (c != std::string::npos) line.erase(c);
        all += line + "\n";
    }
    std::istringstream s(all);
    if (!(s >> tok) || tok != "OFF") die(std::string(path) + ": not an OFF file (no OFF magic)");
    long nv, nf, ne;
    if (!(s >> nv >> nf >> ne) || nv < 0 || nf < 0) die(std::string(path) + ": bad OFF counts");
    p.reserve(nv);
    for (long i = 0; i < nv; i++) {
        double x, y, z;
        if (!(s >> x >> y >> z)) die(std::string(path) + ": vertex " + std::to_string(i) + " unreadable");
        p.push_back(Point(x, y, z));
    }
    f.reserve(3 * nf);
    for (long i = 0; i < nf; i++) {
        long k, a, b, c2;
        if (!(s >> k) || k != 3) die(std::string(path) + ": face " + std::to_string(i) + " is not a triangle");
        if (!(s >> a >> b >> c2) || a < 0 || b < 0 || c2 < 0 || a >= nv || b >= nv || c2 >= nv)
            die(std::string(path) + ": face " + std::to_string(i) + " has a bad vertex index");
        f.push_back((int) a);
        f.push_back((int) b);
        f.push_back((int) c2);
    }
}

struct Result {
    double H, K, k1, k2, d1[3], n[3];
};

static void fit_one(const std::vector<Point> &pts, int degree, const Vector &mnormal, Result &r, double &secs)
{
    const double nan = std::nan("");
    r = Result{nan, nan, nan, nan, {nan, nan, nan}, {nan, nan, nan}};
    if (pts.size() < (size_t) ((degree + 1) * (degree + 2) / 2)) return;
    Fitter fit;
    Monge mf;
    try {
        auto t0 = std::chrono::steady_clock::now();
        mf = fit(pts.begin(), pts.end(), degree, 2);
        auto t1 = std::chrono::steady_clock::now();
        secs += std::chrono::duration<double>(t1 - t0).count();
    } catch (const std::exception &) {
        return;
    }
    mf.comply_wrt_given_normal(mnormal);
    double c1 = mf.principal_curvatures(0), c2 = mf.principal_curvatures(1);
    Vector dmin = mf.minimal_principal_direction(), nn = mf.normal_direction();
    r.k1 = -c2;
    r.k2 = -c1;
    r.H = 0.5 * (r.k1 + r.k2);
    r.K = r.k1 * r.k2;
    for (int i = 0; i < 3; i++) {
        r.d1[i] = dmin[i];
        r.n[i] = nn[i];
    }
}

int main(int argc, char **argv)
{
    long stride = 0, runs = 0;
    if (argc == 7 && std::strcmp(argv[4], "--subset") == 0) {
        char *e1, *e2;
        stride = std::strtol(argv[5], &e1, 10);
        runs = std::strtol(argv[6], &e2, 10);
        if (*e1 || *e2 || stride < 1 || runs < 1 || runs > 100) {
            std::fprintf(stderr, "cgal_jet: --subset wants STRIDE >= 1 and RUNS in [1, 100], not '%s' '%s'\n",
                         argv[5], argv[6]);
            return 2;
        }
    } else if (argc != 4) {
        std::fprintf(stderr, "usage: cgal_jet IN.off OUT.tsv TIMES.tsv [--subset STRIDE RUNS]\n");
        return 2;
    }
    std::vector<Point> p;
    std::vector<int> f;
    read_off(argv[1], p, f);
    const size_t nv = p.size(), nf = f.size() / 3;

    /* vertex -> vertex adjacency (CSR) and area-weighted vertex normals */
    std::vector<int> deg(nv + 1, 0), adj;
    std::vector<Vector> mnormal(nv, Vector(0, 0, 0));
    for (size_t t = 0; t < nf; t++)
        for (int e = 0; e < 3; e++) {
            deg[f[3 * t + e] + 1] += 2;
        }
    for (size_t i = 0; i < nv; i++) deg[i + 1] += deg[i];
    adj.resize(deg[nv]);
    std::vector<int> fill(deg.begin(), deg.end() - 1);
    for (size_t t = 0; t < nf; t++) {
        int a = f[3 * t], b = f[3 * t + 1], c = f[3 * t + 2];
        Vector cr = CGAL::cross_product(p[b] - p[a], p[c] - p[a]);
        mnormal[a] = mnormal[a] + cr;
        mnormal[b] = mnormal[b] + cr;
        mnormal[c] = mnormal[c] + cr;
        adj[fill[a]++] = b; adj[fill[a]++] = c;
        adj[fill[b]++] = c; adj[fill[b]++] = a;
        adj[fill[c]++] = a; adj[fill[c]++] = b;
    }

    const int degrees[2] = {2, 3};
    std::vector<Result> res[2];
    double secs[2] = {0, 0};
    res[0].resize(nv);
    res[1].resize(nv);
    std::vector<int> mark(nv, -1), ring;
    std::vector<Point> pts;
    std::vector<size_t> sub_v, sub_off(1, 0);   /* --subset: vertices, offsets into sub_pts */
    std::vector<Point> sub_pts;
    const Result none = {std::nan(""), std::nan(""), std::nan(""), std::nan(""),
                         {std::nan(""), std::nan(""), std::nan("")}, {std::nan(""), std::nan(""), std::nan("")}};
    if (stride) {
        res[0].assign(nv, none);
        res[1].assign(nv, none);
    }
    for (size_t v = 0; v < nv; v += stride ? (size_t) stride : 1) {
        /* the two-ring of v, v included, each vertex once */
        ring.clear();
        ring.push_back((int) v);
        mark[v] = (int) v;
        for (int level = 0, lo = 0; level < 2; level++) {
            int hi = (int) ring.size();
            for (int i = lo; i < hi; i++)
                for (int j = deg[ring[i]]; j < deg[ring[i] + 1]; j++) {
                    int w = adj[j];
                    if (mark[w] != (int) v) {
                        mark[w] = (int) v;
                        ring.push_back(w);
                    }
                }
            lo = hi;
        }
        pts.clear();
        for (int w : ring) pts.push_back(p[w]);
        if (stride) {   /* the subset's point sets, kept for the passes */
            sub_v.push_back(v);
            sub_off.push_back(sub_off.back() + pts.size());
            sub_pts.insert(sub_pts.end(), pts.begin(), pts.end());
        } else
            for (int d = 0; d < 2; d++) fit_one(pts, degrees[d], mnormal[v], res[d][v], secs[d]);
    }

    /* --subset: RUNS passes over the kept point sets, per degree */
    struct pass { int degree; long run; double secs, cpu; };
    std::vector<pass> passes;
    for (long r = 0; r < runs; r++)
        for (int d = 0; d < 2; d++) {
            double s = 0.0;
            struct timespec c0, c1;
            clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c0);
            for (size_t i = 0; i < sub_v.size(); i++) {
                pts.assign(sub_pts.begin() + (long) sub_off[i], sub_pts.begin() + (long) sub_off[i + 1]);
                Result rr;
                fit_one(pts, degrees[d], mnormal[sub_v[i]], rr, s);
                Result &keep = res[d][sub_v[i]];
                if (r == 0)
                    keep = rr;
                else if (!(rr.H == keep.H || (std::isnan(rr.H) && std::isnan(keep.H))))
                    die("--subset: vertex " + std::to_string(sub_v[i]) + " fitted differently in pass " +
                        std::to_string(r + 1));
            }
            clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c1);
            passes.push_back({degrees[d], r + 1, s,
                              (double) (c1.tv_sec - c0.tv_sec) + 1e-9 * (double) (c1.tv_nsec - c0.tv_nsec)});
        }

    FILE *out = std::fopen(argv[2], "w");
    if (!out) die(std::string(argv[2]) + ": cannot write");
    std::fprintf(out, "vertex");
    const char *q[] = {"H", "K", "k1", "k2", "d1x", "d1y", "d1z", "nx", "ny", "nz"};
    for (int d = 0; d < 2; d++)
        for (const char *s : q) std::fprintf(out, "\tcgal_jet%d_%s", degrees[d], s);
    std::fprintf(out, "\n");
    for (size_t v = 0; v < nv; v++) {
        std::fprintf(out, "%zu", v);
        for (int d = 0; d < 2; d++) {
            const Result &r = res[d][v];
            double vals[10] = {r.H, r.K, r.k1, r.k2, r.d1[0], r.d1[1], r.d1[2], r.n[0], r.n[1], r.n[2]};
            for (double x : vals) {
                if (std::isfinite(x)) std::fprintf(out, "\t%.17g", x);
                else std::fprintf(out, "\tnan");
            }
        }
        std::fprintf(out, "\n");
    }
    if (std::fclose(out) != 0) die(std::string(argv[2]) + ": write error");
    FILE *tf = std::fopen(argv[3], "w");
    if (!tf) die(std::string(argv[3]) + ": cannot write");
    if (!stride) {
        std::fprintf(tf, "name\tseconds\tvertices\n");
        for (int d = 0; d < 2; d++) std::fprintf(tf, "cgal_jet%d\t%.9g\t%zu\n", degrees[d], secs[d], nv);
    } else {
        std::fprintf(tf, "name\trun\tseconds\tcpu_seconds\tvertices\tstride\n");
        for (const pass &ps : passes)
            std::fprintf(tf, "cgal_jet%d\t%ld\t%.9g\t%.9g\t%zu\t%ld\n", ps.degree, ps.run, ps.secs, ps.cpu,
                         sub_v.size(), stride);
    }
    if (std::fclose(tf) != 0) die(std::string(argv[3]) + ": write error");
    return 0;
}
