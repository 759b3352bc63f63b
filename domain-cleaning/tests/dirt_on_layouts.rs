//! The dirt layer over the paper's four generated layouts (Sect. 5.2, Fig. 5): dirt exactly on
//! the surfaces, none in gaps or under obstacles, and a map of each.

use domain_cleaning::experiment::CleaningLoop;
use domain_cleaning::{CellKind, CleaningParams, plots};
use hh_swarm::sim::facade::Layout;

#[test]
fn every_layout_has_dirt_on_its_surfaces_only() {
    for (seed, layout) in Layout::ALL.into_iter().enumerate() {
        let facade = layout.generate(seed as u64).unwrap();
        let dirt = CleaningLoop::new(CleaningParams::default(), &facade, &[]).unwrap();
        let grid = dirt.grid();
        let (nx, ny) = grid.cells();
        let mut surfaces_with_dirt = vec![false; facade.surfaces().len()];
        let mut obstacle_cells = 0;
        for j in 0..ny {
            for i in 0..nx {
                let centre = grid.cell_centre(i, j);
                let (kind, dirt) = grid.cell(i, j);
                let under_obstacle = facade
                    .obstacles()
                    .iter()
                    .any(|o| o.distance_to(centre) == 0.0);
                match kind {
                    CellKind::Surface(s) => {
                        assert_eq!(facade.surface_at(centre), Some(s as usize));
                        assert!(!under_obstacle);
                        assert_eq!(dirt, 1.0);
                        surfaces_with_dirt[s as usize] = true;
                    }
                    CellKind::Gap => {
                        assert_eq!(facade.surface_at(centre), None, "{layout} {centre}");
                        assert_eq!(dirt, 0.0);
                    }
                    CellKind::Obstacle => {
                        assert!(under_obstacle);
                        assert_eq!(dirt, 0.0);
                        obstacle_cells += 1;
                    }
                }
            }
        }
        assert!(
            surfaces_with_dirt.iter().all(|&d| d),
            "{layout}: a surface without dirt"
        );
        let expected_surfaces = if matches!(layout, Layout::Gaps | Layout::GapsObstacles) {
            5
        } else {
            1
        };
        assert_eq!(facade.surfaces().len(), expected_surfaces, "{layout}");
        assert_eq!(
            obstacle_cells > 0,
            !facade.obstacles().is_empty(),
            "{layout}"
        );
    }
}

#[test]
fn a_map_of_each_layout_renders() {
    let dir = std::env::temp_dir().join(format!(
        "domain-cleaning-layout-maps-{}",
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    for layout in Layout::ALL {
        let facade = layout.generate(7).unwrap();
        let dirt = CleaningLoop::new(CleaningParams::default(), &facade, &[]).unwrap();
        let path = dir.join(format!("{layout}.png"));
        plots::cleaning_map(&path, &format!("{layout}, fresh dirt"), dirt.grid()).unwrap();
        assert!(std::fs::metadata(&path).unwrap().len() > 10_000, "{layout}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
