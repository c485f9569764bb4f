/* Writes the CGNS fixtures of tests/mesh/data through the CGNS library's own mid-level API (Debian's
 * libcgns-dev), the writer the solvers and mesh generators that export CGNS use. Run by
 * make_solver_fixtures.py:  cc cgns_writer.c -lcgns -lm -o cgns_writer && ./cgns_writer DIR
 *
 *  cgns_structured_transient.cgns  an annular sector of two structured zones (3x2x2 and 2x2x1
 *      cells), a rotational periodic connection between the sector's sides (Periodic_t), and
 *      two time steps (BaseIterativeData, ZoneIterativeData FlowSolutionPointers), each step a
 *      FlowSolution at CellCenter: Pressure (double), VelocityX/Y/Z (float), CellRank (integer).
 *  cgns_structured_vertex.cgns  the same two zones, one FlowSolution at Vertex: Pressure (double),
 *      Temperature (float).
 *  cgns_series_9.cgns, cgns_series_10.cgns  one file per time step (numbered so that their text
 *      order is not their step order): the two zones, each file a FlowSolution at Vertex
 *      (Pressure, Temperature) and one at CellCenter (Density), and BaseIterativeData with the
 *      file's one time.
 *  cgns_unstructured_mixed.cgns  one unstructured zone: a HEXA_8 section of 2 cells, a MIXED
 *      section of a hexahedron and a wedge, and a QUAD_4 boundary section; Pressure at the
 *      vertices and Density at the cell centres.
 *  cgns_periodic_sector.cgns  one structured zone, a 45° sector (6x4x3 vertices) whose two sides
 *      are connected to each other by a rotation of 45° about z (Periodic_t, the zone its own
 *      donor): one of 8 copies of a wheel, as a single-passage turbomachinery run writes it;
 *      Pressure at the vertices.
 */
#include <cgnslib.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CHECK(call)                                                            \
    do {                                                                       \
        if ((call) != CG_OK) {                                                 \
            fprintf(stderr, "%s:%d: %s\n", __FILE__, __LINE__, cg_get_error()); \
            exit(1);                                                           \
        }                                                                      \
    } while (0)

static const double kPi = 3.14159265358979323846;

/* Zone z of the sector: ni x nj x nk vertices over theta in [t0, t1], r in [1, 2], z in [0, h]. */
static void sector_zone(int fn, int base, const char* name, int ni, int nj, int nk, double t0, double t1, int* zone) {
    cgsize_t size[9] = {ni, nj, nk, ni - 1, nj - 1, nk - 1, 0, 0, 0};
    CHECK(cg_zone_write(fn, base, name, size, CGNS_ENUMV(Structured), zone));
    const int n = ni * nj * nk;
    double* x = malloc(sizeof(double) * n);
    double* y = malloc(sizeof(double) * n);
    double* zc = malloc(sizeof(double) * n);
    for (int k = 0; k < nk; ++k)
        for (int j = 0; j < nj; ++j)
            for (int i = 0; i < ni; ++i) {
                const int v = i + ni * (j + nj * k);
                const double t = t0 + (t1 - t0) * i / (ni - 1);
                const double r = 1.0 + j / (double)(nj - 1) + 0.01 * k;
                x[v] = r * cos(t);
                y[v] = r * sin(t);
                zc[v] = 0.4 * k / (double)(nk - 1) + 0.05 * r;
            }
    int c;
    CHECK(cg_coord_write(fn, base, *zone, CGNS_ENUMV(RealDouble), "CoordinateX", x, &c));
    CHECK(cg_coord_write(fn, base, *zone, CGNS_ENUMV(RealDouble), "CoordinateY", y, &c));
    CHECK(cg_coord_write(fn, base, *zone, CGNS_ENUMV(RealDouble), "CoordinateZ", zc, &c));
    free(x);
    free(y);
    free(zc);
}

static void cell_solution(int fn, int base, int zone, int zone_index, int cells, int step, const char* name) {
    int sol, f;
    CHECK(cg_sol_write(fn, base, zone, name, CGNS_ENUMV(CellCenter), &sol));
    double* p = malloc(sizeof(double) * cells);
    float* u[3] = {malloc(sizeof(float) * cells), malloc(sizeof(float) * cells), malloc(sizeof(float) * cells)};
    int* rank = malloc(sizeof(int) * cells);
    for (int c = 0; c < cells; ++c) {
        p[c] = 101325.0 + c / 3.0 + sqrt(2.0) * step + 1000.0 * zone_index;
        u[0][c] = (float)(c / 7.0 + step);
        u[1][c] = (float)(-c / 9.0 + zone_index);
        u[2][c] = (float)(sqrt(c + 1.0) * (step + 1));
        rank[c] = c * 10 + zone_index;
    }
    CHECK(cg_field_write(fn, base, zone, sol, CGNS_ENUMV(RealDouble), "Pressure", p, &f));
    CHECK(cg_field_write(fn, base, zone, sol, CGNS_ENUMV(RealSingle), "VelocityX", u[0], &f));
    CHECK(cg_field_write(fn, base, zone, sol, CGNS_ENUMV(RealSingle), "VelocityY", u[1], &f));
    CHECK(cg_field_write(fn, base, zone, sol, CGNS_ENUMV(RealSingle), "VelocityZ", u[2], &f));
    CHECK(cg_field_write(fn, base, zone, sol, CGNS_ENUMV(Integer), "CellRank", rank, &f));
    free(p);
    for (int k = 0; k < 3; ++k) free(u[k]);
    free(rank);
}

static void vertex_solution(int fn, int base, int zone, int zone_index, int vertices, int step) {
    int sol, f;
    CHECK(cg_sol_write(fn, base, zone, "FlowSolution", CGNS_ENUMV(Vertex), &sol));
    double* p = malloc(sizeof(double) * vertices);
    float* t = malloc(sizeof(float) * vertices);
    for (int v = 0; v < vertices; ++v) {
        p[v] = 2.0e5 + v / 3.0 + 100.0 * zone_index + 7.0 * step;
        t[v] = (float)(288.15 + v / 11.0 - zone_index + sqrt(3.0) * step);
    }
    CHECK(cg_field_write(fn, base, zone, sol, CGNS_ENUMV(RealDouble), "Pressure", p, &f));
    CHECK(cg_field_write(fn, base, zone, sol, CGNS_ENUMV(RealSingle), "Temperature", t, &f));
    free(p);
    free(t);
}

/* The two zones of the sector and the periodic connection between its sides. */
static void sector(int fn, int base, int zones[2]) {
    const double sector_angle = 40.0 * kPi / 180.0;
    sector_zone(fn, base, "blade_1", 4, 3, 3, 0.0, 0.5 * sector_angle, &zones[0]);
    sector_zone(fn, base, "blade_2", 3, 3, 2, 0.5 * sector_angle, sector_angle, &zones[1]);
    /* blade_1's i = 1 face meets blade_2's i = imax face after a rotation by the sector angle:
       only their j ranges match, so the connection covers the j-k faces at k = 1..2. */
    cgsize_t range[6] = {1, 1, 1, 1, 3, 2};
    cgsize_t donor[6] = {3, 1, 1, 3, 3, 2};
    int transform[3] = {1, 2, 3};
    int conn;
    CHECK(cg_1to1_write(fn, base, zones[0], "Periodic_blade_1", "blade_2", range, donor, transform, &conn));
    const float centre[3] = {0.0f, 0.0f, 0.0f};
    const float angle[3] = {0.0f, 0.0f, (float)sector_angle};
    const float translation[3] = {0.0f, 0.0f, 0.0f};
    CHECK(cg_1to1_periodic_write(fn, base, zones[0], conn, centre, angle, translation));
}

static void structured_transient(const char* dir) {
    char path[4096];
    snprintf(path, sizeof path, "%s/cgns_structured_transient.cgns", dir);
    int fn, base, zones[2];
    CHECK(cg_open(path, CG_MODE_WRITE, &fn));
    CHECK(cg_base_write(fn, "Rotor", 3, 3, &base));
    CHECK(cg_simulation_type_write(fn, base, CGNS_ENUMV(TimeAccurate)));
    sector(fn, base, zones);
    const int cells[2] = {3 * 2 * 2, 2 * 2 * 1};
    const double times[2] = {0.0, 0.125};
    for (int z = 0; z < 2; ++z)
        for (int s = 0; s < 2; ++s) {
            char name[33];
            snprintf(name, sizeof name, "FlowSolution_%d", s + 1);
            cell_solution(fn, base, zones[z], z, cells[z], s, name);
        }
    CHECK(cg_biter_write(fn, base, "TimeIterValues", 2));
    CHECK(cg_goto(fn, base, "BaseIterativeData_t", 1, "end"));
    cgsize_t two = 2;
    CHECK(cg_array_write("TimeValues", CGNS_ENUMV(RealDouble), 1, &two, times));
    for (int z = 0; z < 2; ++z) {
        CHECK(cg_ziter_write(fn, base, zones[z], "ZoneIterativeData"));
        CHECK(cg_goto(fn, base, "Zone_t", zones[z], "ZoneIterativeData_t", 1, "end"));
        char pointers[2][32];
        memset(pointers, ' ', sizeof pointers);
        memcpy(pointers[0], "FlowSolution_1", 14);
        memcpy(pointers[1], "FlowSolution_2", 14);
        cgsize_t dims[2] = {32, 2};
        CHECK(cg_array_write("FlowSolutionPointers", CGNS_ENUMV(Character), 2, dims, pointers));
    }
    CHECK(cg_close(fn));
}

static void structured_vertex(const char* dir) {
    char path[4096];
    snprintf(path, sizeof path, "%s/cgns_structured_vertex.cgns", dir);
    int fn, base, zones[2];
    CHECK(cg_open(path, CG_MODE_WRITE, &fn));
    CHECK(cg_base_write(fn, "Rotor", 3, 3, &base));
    sector(fn, base, zones);
    vertex_solution(fn, base, zones[0], 0, 4 * 3 * 3, 0);
    vertex_solution(fn, base, zones[1], 1, 3 * 3 * 2, 0);
    CHECK(cg_close(fn));
}

static void series_step(const char* dir, int step) {
    char path[4096];
    snprintf(path, sizeof path, "%s/cgns_series_%d.cgns", dir, step);
    int fn, base, zones[2], sol, f;
    CHECK(cg_open(path, CG_MODE_WRITE, &fn));
    CHECK(cg_base_write(fn, "Rotor", 3, 3, &base));
    CHECK(cg_simulation_type_write(fn, base, CGNS_ENUMV(TimeAccurate)));
    sector(fn, base, zones);
    const int vertices[2] = {4 * 3 * 3, 3 * 3 * 2}, cells[2] = {3 * 2 * 2, 2 * 2 * 1};
    for (int z = 0; z < 2; ++z) {
        vertex_solution(fn, base, zones[z], z, vertices[z], step);
        double rho[12];
        for (int c = 0; c < cells[z]; ++c) rho[c] = 1.225 + c / 9.0 + step / 7.0 + z;
        CHECK(cg_sol_write(fn, base, zones[z], "CellSolution", CGNS_ENUMV(CellCenter), &sol));
        CHECK(cg_field_write(fn, base, zones[z], sol, CGNS_ENUMV(RealDouble), "Density", rho, &f));
    }
    const double time = 0.25 * step;
    CHECK(cg_biter_write(fn, base, "TimeIterValues", 1));
    CHECK(cg_goto(fn, base, "BaseIterativeData_t", 1, "end"));
    cgsize_t one = 1;
    CHECK(cg_array_write("TimeValues", CGNS_ENUMV(RealDouble), 1, &one, &time));
    CHECK(cg_close(fn));
}

static void unstructured_mixed(const char* dir) {
    char path[4096];
    snprintf(path, sizeof path, "%s/cgns_unstructured_mixed.cgns", dir);
    int fn, base, zone, c, s, sol, f;
    CHECK(cg_open(path, CG_MODE_WRITE, &fn));
    CHECK(cg_base_write(fn, "Stator", 3, 3, &base));
    /* A row of three unit cubes along x (16 vertices) and a wedge on top of the last one. */
    const int nv = 16 + 2;
    double x[18], y[18], z[18];
    for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 2; ++k)
            for (int j = 0; j < 2; ++j) {
                const int v = i * 4 + k * 2 + j;
                x[v] = 0.75 * i + 0.125 * j;
                y[v] = j + 0.0625 * i;
                z[v] = k + 0.03125 * i * j;
            }
    x[16] = 1.5 + 0.0625; y[16] = 0.5; z[16] = 2.0;
    x[17] = 2.25 + 0.0625; y[17] = 0.5; z[17] = 2.0;
    cgsize_t size[3] = {nv, 4, 0};
    CHECK(cg_zone_write(fn, base, "stator", size, CGNS_ENUMV(Unstructured), &zone));
    CHECK(cg_coord_write(fn, base, zone, CGNS_ENUMV(RealDouble), "CoordinateX", x, &c));
    CHECK(cg_coord_write(fn, base, zone, CGNS_ENUMV(RealDouble), "CoordinateY", y, &c));
    CHECK(cg_coord_write(fn, base, zone, CGNS_ENUMV(RealDouble), "CoordinateZ", z, &c));
/* Vertex (i, j, k) of the cube row, 1-based as CGNS numbers them. */
#define V(i, j, k) ((i) * 4 + (k) * 2 + (j) + 1)
#define CUBE(i) V(i, 0, 0), V(i + 1, 0, 0), V(i + 1, 1, 0), V(i, 1, 0), V(i, 0, 1), V(i + 1, 0, 1), V(i + 1, 1, 1), V(i, 1, 1)
    cgsize_t hexes[16] = {CUBE(0), CUBE(1)};
    CHECK(cg_section_write(fn, base, zone, "Hexahedra", CGNS_ENUMV(HEXA_8), 1, 2, 0, hexes, &s));
    cgsize_t mixed[9 + 7] = {CGNS_ENUMV(HEXA_8), CUBE(2),
                             CGNS_ENUMV(PENTA_6), V(2, 0, 1), V(3, 0, 1), 17, V(2, 1, 1), V(3, 1, 1), 18};
    cgsize_t mixed_offsets[3] = {0, 9, 16};
    CHECK(cg_poly_section_write(fn, base, zone, "Mixed", CGNS_ENUMV(MIXED), 3, 4, 0, mixed, mixed_offsets, &s));
    cgsize_t quads[4] = {V(0, 0, 0), V(0, 1, 0), V(0, 1, 1), V(0, 0, 1)};
    CHECK(cg_section_write(fn, base, zone, "Inlet", CGNS_ENUMV(QUAD_4), 5, 5, 0, quads, &s));
    double p[18];
    for (int v = 0; v < nv; ++v) p[v] = 5.0e4 + v / 3.0;
    CHECK(cg_sol_write(fn, base, zone, "VertexSolution", CGNS_ENUMV(Vertex), &sol));
    CHECK(cg_field_write(fn, base, zone, sol, CGNS_ENUMV(RealDouble), "Pressure", p, &f));
    double rho[4] = {1.0 / 3.0, sqrt(2.0), 1.0 / 7.0, kPi};
    CHECK(cg_sol_write(fn, base, zone, "CellSolution", CGNS_ENUMV(CellCenter), &sol));
    CHECK(cg_field_write(fn, base, zone, sol, CGNS_ENUMV(RealDouble), "Density", rho, &f));
    CHECK(cg_close(fn));
}

/* One zone periodic onto itself: its i = 1 face (θ = 0) meets its i = imax face (θ = 45°) after a
   rotation by 45° about z, vertex for vertex. */
static void periodic_sector(const char* dir) {
    char path[4096];
    snprintf(path, sizeof path, "%s/cgns_periodic_sector.cgns", dir);
    int fn, base, zone, conn;
    const double sector_angle = 45.0 * kPi / 180.0;
    CHECK(cg_open(path, CG_MODE_WRITE, &fn));
    CHECK(cg_base_write(fn, "Stage", 3, 3, &base));
    sector_zone(fn, base, "passage", 6, 4, 3, 0.0, sector_angle, &zone);
    cgsize_t range[6] = {1, 1, 1, 1, 4, 3};
    cgsize_t donor[6] = {6, 1, 1, 6, 4, 3};
    int transform[3] = {1, 2, 3};
    CHECK(cg_1to1_write(fn, base, zone, "Periodic_passage", "passage", range, donor, transform, &conn));
    const float centre[3] = {0.0f, 0.0f, 0.0f};
    const float angle[3] = {0.0f, 0.0f, (float)sector_angle};
    const float translation[3] = {0.0f, 0.0f, 0.0f};
    CHECK(cg_1to1_periodic_write(fn, base, zone, conn, centre, angle, translation));
    vertex_solution(fn, base, zone, 0, 6 * 4 * 3, 0);
    CHECK(cg_close(fn));
}

int main(int argc, char** argv) {
    if (argc != 2) {
        fprintf(stderr, "usage: %s DIR\n", argv[0]);
        return 2;
    }
    structured_transient(argv[1]);
    structured_vertex(argv[1]);
    series_step(argv[1], 9);
    series_step(argv[1], 10);
    unstructured_mixed(argv[1]);
    periodic_sector(argv[1]);
    return 0;
}
