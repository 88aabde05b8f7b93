// Flat-earth conversion between local NED offsets and WGS-84 latitude/longitude about a datum
// (Fossen 2021, Ch. 2; MSS flat2llh.m): valid for offsets of a few km, as in DP.
#pragma once

namespace dp::plant {

struct GeodeticDatum {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
};

struct LatLon {
  double latitude_deg;
  double longitude_deg;
};

LatLon flat_earth_to_geodetic(const GeodeticDatum& datum, double north_m, double east_m);

}  // namespace dp::plant
