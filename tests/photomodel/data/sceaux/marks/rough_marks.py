# Rough marks (full-resolution pixels, read from tick-marked crops and median profiles) that
# refine.py turns into sub-pixel edges: (photo, block, edge, p0, p1, band_px, polarity, ridge).
# body [4,5]: the lower edge of the cornice's fascia (bright band) over the dentils;
# body [0,1]: the water table's lower edge (the ledge over the basement windows);
# body [0,4], [1,5]: the drainpipes in the concave corners with the pavilions (a bright thin line);
# roof [4,5]: the ridge against the sky; roof [0,4], [1,5]: the hips against the sky.
# Entries 12, 15, 19 and 20 (100_7100's left water table and left ridge, 100_7107's water table)
# are not in project.json: their fits wander (pedestals, stairs, chimneys), see ../README.md.
LEFT_OUT = {12, 15, 19, 20}
E = [
 ('7103', 'body', [4, 5], (700, 1022), (1180, 1035), 6, -1, False),
 ('7103', 'body', [4, 5], (1615, 1048.5), (2055, 1061.7), 6, -1, False),
 ('7103', 'body', [0, 1], (700, 1646), (1150, 1652), 6, -1, False),
 ('7103', 'body', [0, 1], (1700, 1649), (2050, 1651), 6, -1, False),
 ('7103', 'body', [0, 4], (650, 1080), (628, 1700), 6, +1, True),
 ('7103', 'body', [1, 5], (2086, 1080), (2105, 1700), 6, +1, True),
 ('7103', 'roof', [4, 5], (850, 648), (1180, 660), 8, -1, False),
 ('7103', 'roof', [4, 5], (1560, 678), (1860, 695), 8, -1, False),
 ('7103', 'roof', [0, 4], (697, 880), (820, 680), 8, -1, False),
 ('7103', 'roof', [1, 5], (1872, 703), (1925, 770), 8, -1, False),
 ('7100', 'body', [4, 5], (900, 962.4), (1335, 1011.9), 6, -1, False),
 ('7100', 'body', [4, 5], (1790, 1065), (2134, 1106.8), 6, -1, False),
 ('7100', 'body', [0, 1], (900, 1708), (1390, 1717), 8, -1, False),
 ('7100', 'body', [0, 1], (1800, 1707), (2150, 1707), 8, -1, False),
 ('7100', 'body', [1, 5], (2165, 1160), (2184, 1700), 6, +1, True),
 ('7100', 'roof', [4, 5], (830, 542), (1195, 600), 10, -1, False),
 ('7100', 'roof', [4, 5], (1608, 670), (1867, 725), 10, -1, False),
 ('7107', 'body', [4, 5], (840, 1158.5), (1270, 1142.5), 6, -1, False),
 ('7107', 'body', [4, 5], (1710, 1124.9), (2280, 1102.1), 6, -1, False),
 ('7107', 'body', [0, 1], (850, 1774), (1250, 1778), 8, -1, False),
 ('7107', 'body', [0, 1], (1750, 1820), (2250, 1820), 8, -1, False),
 ('7107', 'body', [0, 4], (814, 1200), (771, 1800), 6, +1, True),
 ('7107', 'roof', [4, 5], (1100, 763), (1417, 750), 10, -1, False),
 ('7107', 'roof', [4, 5], (1683, 725), (2167, 700), 10, -1, False),
 ('7107', 'roof', [0, 4], (1022, 868), (1090, 779), 6, -1, False),
 ('7107', 'roof', [1, 5], (2175, 700), (2283, 900), 10, -1, False),
]
