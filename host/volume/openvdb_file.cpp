/* The one translation unit that uses libopenvdb: grids listed and copied out, every
 * exception caught here. Built as a module of its own (tracklab_openvdb.so), which the
 * program loads on its first OpenVDB call (host/volume/openvdb_module.c). */
#include "volume/library_call.hpp"
#include "volume/volume_file.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/Count.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

namespace
{

void copy_text(char *out, size_t size, const std::string &text)
{
    std::snprintf(out, size, "%s", text.c_str());
}

template <typename GridT> void describe_values(const GridT &grid, volume_grid_info *info)
{
    info->scalar = 1;
    info->background = double(grid.background());
    if (grid.activeVoxelCount() == 0)
        return;
    auto extrema = openvdb::tools::minMax(grid.tree());
    info->value_min = double(extrema.min());
    info->value_max = double(extrema.max());
}

void describe(const openvdb::GridBase &grid, volume_grid_info *info)
{
    std::memset(info, 0, sizeof *info);
    copy_text(info->name, sizeof info->name, grid.getName());
    std::string type = grid.valueType();
    if (grid.saveFloatAsHalf())
        type += " (half on disk)";
    copy_text(info->type, sizeof info->type, type);
    const openvdb::math::Transform &transform = grid.transform();
    info->linear = transform.isLinear();
    copy_text(info->map, sizeof info->map, transform.mapType());
    info->active_voxels = grid.activeVoxelCount();
    openvdb::CoordBBox box = grid.evalActiveVoxelBoundingBox();
    for (int a = 0; a < 3; a++) {
        info->index_min[a] = box.min()[a];
        info->index_max[a] = box.max()[a];
    }
    if (info->linear) {
        /* Columns from the images of the unit vectors: no matrix convention to get wrong. */
        openvdb::Vec3d origin = transform.indexToWorld(openvdb::Vec3d(0, 0, 0));
        for (int c = 0; c < 3; c++) {
            openvdb::Vec3d unit(0, 0, 0);
            unit[c] = 1;
            openvdb::Vec3d column = transform.indexToWorld(unit) - origin;
            for (int r = 0; r < 3; r++)
                info->index_to_world[r][c] = column[r];
        }
        for (int r = 0; r < 3; r++)
            info->index_to_world[r][3] = origin[r];
    }
    if (const auto *f = dynamic_cast<const openvdb::FloatGrid *>(&grid))
        describe_values(*f, info);
    else if (const auto *d = dynamic_cast<const openvdb::DoubleGrid *>(&grid))
        describe_values(*d, info);
}

template <typename GridT> void copy_voxels(const GridT &grid, volume *v)
{
    auto accessor = grid.getConstAccessor();
    float *out = v->data;
    for (int k = 0; k < v->n[2]; k++)
        for (int j = 0; j < v->n[1]; j++)
            for (int i = 0; i < v->n[0]; i++)
                *out++ = float(
                    accessor.getValue(openvdb::Coord(v->lo[0] + i, v->lo[1] + j, v->lo[2] + k)));
}

openvdb::GridPtrVecPtr read_all(const char *path)
{
    openvdb::initialize();
    openvdb::io::File file(path);
    file.open(false); /* no delayed loading: the file is read once, here */
    openvdb::GridPtrVecPtr grids = file.getGrids();
    file.close();
    return grids;
}

/* The program's allocator, given at the module's entry. */
void (*allocate_grid)(volume *v, const char *name, const volume_grid_info *info);

int list(const char *path, volume_grid_info **grids, int *count, char *error)
{
    *grids = nullptr;
    *count = 0;
    return library_call(error, "OpenVDB cannot read it", [&]() -> int {
        openvdb::GridPtrVecPtr all = read_all(path);
        auto *infos = static_cast<volume_grid_info *>(
            std::calloc(all->size() ? all->size() : 1, sizeof(volume_grid_info)));
        if (!infos)
            throw std::bad_alloc();
        for (size_t g = 0; g < all->size(); g++)
            describe(*(*all)[g], &infos[g]);
        *grids = infos;
        *count = int(all->size());
        return 0;
    });
}

int load(const char *path, const char *name, volume_grid_info *info, volume *v, char *note,
         char *error)
{
    note[0] = '\0';
    return library_call(error, "OpenVDB cannot read it", [&]() -> int {
        openvdb::GridPtrVecPtr all = read_all(path);
        openvdb::GridBase::Ptr grid;
        std::string names;
        for (const auto &g : *all) {
            names += (names.empty() ? "" : ", ") + g->getName();
            if (!grid && g->getName() == name)
                grid = g;
        }
        if (!grid) {
            std::snprintf(error, VOLUME_MESSAGE_SIZE, "no grid '%s' (the file has: %s)", name,
                          names.c_str());
            return -1;
        }
        describe(*grid, info);
        if (!info->scalar || !info->linear || info->active_voxels == 0)
            return 0; /* the caller refuses it, naming why */
        allocate_grid(v, name, info);
        if (auto f = openvdb::gridPtrCast<openvdb::FloatGrid>(grid)) {
            copy_voxels(*f, v);
        } else if (auto d = openvdb::gridPtrCast<openvdb::DoubleGrid>(grid)) {
            copy_voxels(*d, v);
            std::snprintf(note, VOLUME_MESSAGE_SIZE, "grid '%s' is double: loaded as float", name);
        }
        return 0;
    });
}

int write(const char *path, const volume *v, const char *name, char *error)
{
    return library_call(error, "OpenVDB cannot write it", [&]() -> int {
        openvdb::initialize();
        openvdb::FloatGrid::Ptr grid = openvdb::FloatGrid::create(0.0f);
        grid->setName(name);
        /* OpenVDB maps row vectors: world = index * M, the translation in the last row. */
        openvdb::Mat4d m = openvdb::Mat4d::identity();
        for (int r = 0; r < 3; r++) {
            for (int c = 0; c < 3; c++)
                m(c, r) = v->index_to_world[r][c];
            m(3, r) = v->index_to_world[r][3];
        }
        grid->setTransform(openvdb::math::Transform::createLinearTransform(m));
        auto accessor = grid->getAccessor();
        const float *value = v->data;
        for (int k = 0; k < v->n[2]; k++)
            for (int j = 0; j < v->n[1]; j++)
                for (int i = 0; i < v->n[0]; i++)
                    accessor.setValueOn(openvdb::Coord(v->lo[0] + i, v->lo[1] + j, v->lo[2] + k),
                                        *value++);
        openvdb::io::File(path).write({grid});
        return 0;
    });
}

} // namespace

extern "C" void tracklab_openvdb_module_1(openvdb_module *module)
{
    allocate_grid = module->allocate_grid;
    module->list = list;
    module->load = load;
    module->write = write;
}
