"""Reading occurrence records: OBIS CSV, GBIF simple (TAB), lat/lon tables (issue 16 item 4)."""

from pathlib import Path

import numpy as np
import pytest

from featherstar.environment.occurrences import OccurrenceRecords, read_occurrences
from featherstar.errors import InputError

FIXTURE = Path(__file__).resolve().parents[1] / "data" / "obis_promachocrinus_example.csv"

#: The column header of a GBIF "simple" occurrence download (TAB-separated), in its order.
GBIF_HEADER = (
    "gbifID datasetKey occurrenceID kingdom phylum class order family genus species "
    "infraspecificEpithet taxonRank scientificName verbatimScientificName "
    "verbatimScientificNameAuthorship countryCode locality stateProvince occurrenceStatus "
    "individualCount publishingOrgKey decimalLatitude decimalLongitude "
    "coordinateUncertaintyInMeters coordinatePrecision elevation elevationAccuracy depth "
    "depthAccuracy eventDate day month year taxonKey speciesKey basisOfRecord institutionCode "
    "collectionCode catalogNumber recordNumber identifiedBy dateIdentified license rightsHolder "
    "recordedBy typeStatus establishmentMeans lastInterpreted mediaType issue"
).split()


def gbif_file(path, rows):
    """A GBIF-like simple download: *rows* are dicts of the columns to fill."""
    lines = ["\t".join(GBIF_HEADER)]
    for row in rows:
        lines.append("\t".join(str(row.get(c, "")) for c in GBIF_HEADER))
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def test_obis_fixture_is_read_with_ids_depths_and_quoted_localities():
    rec = read_occurrences(FIXTURE)
    assert len(rec) == 12
    assert rec.columns["lat"] == "decimalLatitude" and rec.columns["lon"] == "decimalLongitude"
    assert rec.columns["delimiter"] == ","
    assert rec.columns["id"] == "occurrenceID"
    assert rec.ids[0] == "example:occ:001"
    # a locality with a comma is one quoted field: the next columns stay aligned
    assert rec.lat[0] == -74.5 and rec.lon[0] == -30.25
    # depth column empty: the middle of minimum/maximumDepthInMeters (280-320 m)
    assert rec.depth[0] == pytest.approx(300.0)
    assert rec.valid.all()
    assert (rec.lat > -60).sum() == 2   # South Georgia and Kerguelen


def test_gbif_tab_file_with_a_stray_quote(tmp_path):
    path = gbif_file(tmp_path / "0001234-250101.csv", [
        {"gbifID": 11, "decimalLatitude": -66.5, "decimalLongitude": 140.0, "depth": 300,
         "locality": 'off "Dumont d\'Urville, station'},   # unbalanced quote in a TSV
        {"gbifID": 12, "decimalLatitude": -70.0, "decimalLongitude": -10.0},
    ])
    rec = read_occurrences(path)
    assert rec.columns["delimiter"] == "TAB"
    assert rec.columns["id"] == "gbifID"  # occurrenceID empty: the next id column
    assert rec.ids == ["11", "12"]
    np.testing.assert_allclose(rec.lat, [-66.5, -70.0])
    np.testing.assert_allclose(rec.lon, [140.0, -10.0])
    assert rec.depth[0] == 300.0 and np.isnan(rec.depth[1])


def test_plain_lat_lon_semicolon_and_bom(tmp_path):
    path = tmp_path / "points.csv"
    path.write_text("\ufeffLat;Lon\n-70.5;20\n-65;-100.25\n", encoding="utf-8")
    rec = read_occurrences(path)
    assert rec.columns["delimiter"] == ";"
    assert rec.ids == ["row 2", "row 3"]   # no id column: the line numbers
    np.testing.assert_allclose(rec.lat, [-70.5, -65.0])


def test_bad_coordinates_are_counted_and_named_not_dropped(tmp_path):
    path = tmp_path / "occ.csv"
    path.write_text("occurrenceID,decimalLatitude,decimalLongitude\n"
                    "a,-70,10\nb,seventy,10\nc,-95,10\nd,,10\ne,-70,400\n")
    rec = read_occurrences(path)
    assert len(rec) == 5
    assert rec.valid.tolist() == [True, False, False, False, False]
    assert [n.split()[0] for n in rec.invalid["non-numeric"]] == ["b"]
    assert [n.split()[0] for n in rec.invalid["out of range"]] == ["c", "e"]
    assert [n.split()[0] for n in rec.invalid["missing"]] == ["d"]
    assert "seventy" in rec.invalid["non-numeric"][0]


def test_missing_coordinate_columns_name_the_file_and_the_columns(tmp_path):
    path = tmp_path / "occ.csv"
    path.write_text("id,y,x\n1,-70,10\n")
    with pytest.raises(InputError) as err:
        read_occurrences(path)
    text = str(err.value)
    assert str(path) in text and "decimalLatitude" in text and "found id, y, x" in text


@pytest.mark.parametrize("content, words", [("", "empty file"),
                                            ("lat,lon\n", "no data rows")])
def test_empty_tables_are_refused(tmp_path, content, words):
    path = tmp_path / "occ.csv"
    path.write_text(content)
    with pytest.raises(InputError, match=words):
        read_occurrences(path)


def test_missing_file(tmp_path):
    with pytest.raises(InputError, match="file not found"):
        read_occurrences(tmp_path / "nope.csv")


def test_from_points_marks_bad_points():
    rec = OccurrenceRecords.from_points([-70.0, np.nan, -91.0], [0.0, 1.0, 2.0])
    assert rec.valid.tolist() == [True, False, False]
    assert rec.invalid["missing"] == ["point 1"] and rec.invalid["out of range"] == ["point 2"]
