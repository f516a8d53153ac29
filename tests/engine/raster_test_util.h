#pragma once
// Writes small rasters through GDAL at test time (GeoTIFF, ESRI ASCII, PNG, BMP, ...), so the
// raster tests need no committed fixtures. Link GDAL::GDAL to use it.

#include <cpl_string.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace hapsim::test {

/// A raster to write: `values[band][row * width + col]`, row 0 at the top (north).
struct RasterSpec {
  int width = 0, height = 0;
  std::vector<std::vector<double>> values;  // one vector per band
  std::string driver = "GTiff";             // GDAL short name: GTiff, AAIGrid, PNG, BMP, ...
  GDALDataType type = GDT_Float32;
  std::optional<std::array<double, 6>> geotransform;  // none: no georeferencing
  std::string crs;                                    // "EPSG:32633", WKT, ... ("" = none)
  std::optional<double> nodata;
  std::string unit;                     // band unit type ("m", "ft", ...)
  std::vector<GDALColorInterp> interp;  // per band (empty: GDAL's default)
  std::vector<GDALColorEntry> palette;  // band 1 colour table (empty: none)
};

/// Writes `spec` to `path` (through an in-memory dataset and CreateCopy); throws on failure.
inline void writeRaster(const std::string& path, const RasterSpec& spec) {
  static const bool registered = [] {
    GDALAllRegister();
    return true;
  }();
  (void)registered;
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  GDALDriver* out = GetGDALDriverManager()->GetDriverByName(spec.driver.c_str());
  if (!mem || !out) throw std::runtime_error("no GDAL driver " + spec.driver);
  const int bands = static_cast<int>(spec.values.size());
  GDALDatasetUniquePtr ds(mem->Create("", spec.width, spec.height, bands, spec.type, nullptr));
  if (spec.geotransform) {
    std::array<double, 6> gt = *spec.geotransform;
    ds->SetGeoTransform(gt.data());
  }
  if (!spec.crs.empty()) {
    OGRSpatialReference srs;
    srs.SetFromUserInput(spec.crs.c_str());
    srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    ds->SetSpatialRef(&srs);
  }
  for (int b = 0; b < bands; ++b) {
    GDALRasterBand* band = ds->GetRasterBand(b + 1);
    std::vector<double> v = spec.values[static_cast<size_t>(b)];
    if (band->RasterIO(GF_Write, 0, 0, spec.width, spec.height, v.data(), spec.width, spec.height,
                       GDT_Float64, 0, 0, nullptr) != CE_None)
      throw std::runtime_error("cannot fill band");
    if (spec.nodata) band->SetNoDataValue(*spec.nodata);
    if (!spec.unit.empty()) band->SetUnitType(spec.unit.c_str());
    if (static_cast<size_t>(b) < spec.interp.size()) band->SetColorInterpretation(spec.interp[b]);
  }
  if (!spec.palette.empty()) {
    GDALColorTable table;
    for (int i = 0; i < static_cast<int>(spec.palette.size()); ++i)
      table.SetColorEntry(i, &spec.palette[static_cast<size_t>(i)]);
    ds->GetRasterBand(1)->SetColorTable(&table);
    ds->GetRasterBand(1)->SetColorInterpretation(GCI_PaletteIndex);
  }
  GDALDatasetUniquePtr copy(
      out->CreateCopy(path.c_str(), ds.get(), FALSE, nullptr, nullptr, nullptr));
  if (!copy) throw std::runtime_error("cannot write " + path + ": " + CPLGetLastErrorMsg());
}

/// One band of `width` x `height` values from f(col, row).
template <class F>
std::vector<std::vector<double>> bandOf(int width, int height, F&& f) {
  std::vector<double> v(static_cast<size_t>(width) * height);
  for (int r = 0; r < height; ++r)
    for (int c = 0; c < width; ++c) v[static_cast<size_t>(r) * width + c] = f(c, r);
  return {v};
}

}  // namespace hapsim::test
