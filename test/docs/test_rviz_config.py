#!/usr/bin/python3
"""rviz/torso_tracker.rviz is valid YAML (rviz silently ignores a file it cannot parse: no displays, no
window geometry) and shows the torso markers in the depth camera's optical frame beside the images."""
import os
import unittest

import yaml

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


class RvizConfig(unittest.TestCase):
    def setUp(self):
        with open(os.path.join(REPO, 'rviz', 'torso_tracker.rviz')) as f:
            self.config = yaml.safe_load(f)

    def test_parses_and_has_a_window_large_enough_for_the_image_panels(self):
        geometry = self.config['Window Geometry']
        self.assertGreaterEqual(geometry['Width'], 1200)
        self.assertGreaterEqual(geometry['Height'], 800)

    def test_markers_are_shown_in_the_depth_cameras_optical_frame(self):
        manager = self.config['Visualization Manager']
        self.assertEqual(manager['Global Options']['Fixed Frame'], 'camera_depth_optical_frame')
        displays = {d['Class']: d for d in manager['Displays']}
        self.assertEqual(displays['rviz/MarkerArray']['Marker Topic'], '/torso_markers')
        self.assertTrue(displays['rviz/MarkerArray']['Enabled'])
        images = [d['Image Topic'] for d in manager['Displays'] if d['Class'] == 'rviz/Image']
        self.assertIn('/debug_image', images)
        self.assertIn('/camera/depth/image_raw', images)


if __name__ == '__main__':
    unittest.main()
