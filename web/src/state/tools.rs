//! The map's drawing and editing tools as a state machine free of the DOM and of the
//! document: pointer and key events in world metres go in, [`ToolOutcome`]s that the page
//! turns into document edits come out, and [`ToolState::preview`] tells the canvas what a
//! gesture in progress looks like.
//!
//! One gesture gives at most one edit: drags report only previews while they move and one
//! outcome on release, so that each drag is one undo step. The tools judge no shape (a
//! self-intersecting or tiny ring is refused by the page with `sward_core::shape::validate`)
//! and know regions only as rings, by their index in [`MapShapes::regions`].
//!
//! Gestures:
//! - Select: a press on a region selects it (the topmost, the last drawn, where several
//!   overlap) and dragging moves it; on the selected region, dragging a vertex handle moves
//!   the vertex, and pressing an edge-midpoint handle inserts a vertex there (dragged
//!   along, if the press drags); Delete or Backspace removes the selected vertex, else the
//!   selected region; the depot and the landing site are dragged wherever they are; a drag
//!   on empty ground pans, and a click there clears the selection.
//! - Polygon: a click adds a vertex, a double-click, Enter or a click on the first vertex
//!   finishes, Escape cancels, Backspace removes the last vertex; a drag pans.
//! - Rectangle and Circle: a drag from one corner to the other, or from the centre out.
//! - In every tool a drag with Shift held pans, whatever lies under the pointer.

// `ToolState::is_busy` serves the tests alone, so it exists only in test builds.

use sward_core::shape::counter_clockwise;
use sward_core::Point;

use crate::state::view::View;

/// Vertices of the ring that the circle tool draws: enough that the ring's area is within
/// 0.7 % of the disc's, few enough that each vertex stays a handle one can grab.
pub const CIRCLE_VERTICES: usize = 32;

/// How near, in CSS pixels, the pointer must come to a vertex, a handle, a marker or an
/// outline to pick it: about a fingertip's half-width, and the handles' drawn radius plus
/// a margin.
pub const PICK_TOLERANCE_PX: f64 = 8.0;

/// A key the tools react to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Key {
    Enter,
    Escape,
    Backspace,
    Delete,
}

/// An input event, with the pointer's position already in world metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ToolEvent {
    /// The primary button went down; `shift` when Shift was held (a pan, in every tool).
    PointerDown {
        at: Point,
        shift: bool,
    },
    PointerMove {
        at: Point,
    },
    PointerUp {
        at: Point,
    },
    /// The browser's `dblclick`, which follows the two clicks it is made of.
    DoubleClick {
        at: Point,
    },
    Key(Key),
}

/// The tool in the map's toolbar.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Tool {
    /// Select and edit what is on the map; drag empty ground to pan.
    #[default]
    Select,
    Polygon,
    Rectangle,
    Circle,
}

/// What is on the map, read-only, for hit-testing: every region's ring (index = region
/// number; a region the tools should not pick, such as one without a polygon, can be an
/// empty ring), the depot and the landing site.
#[derive(Debug, Clone, Copy)]
pub struct MapShapes<'a> {
    pub regions: &'a [Vec<[f64; 2]>],
    pub depot: Point,
    pub landing: Option<Point>,
}

/// The view's scale as the tools need it: the pick tolerance in metres and the pixels per
/// metre that turn a pan in metres into the pixels the view pans by.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PickScale {
    pub tolerance_m: f64,
    pub pixels_per_metre: f64,
}

impl PickScale {
    /// The scale of `view`, with a tolerance of `tolerance_px` CSS pixels.
    pub fn from_view(view: View, tolerance_px: f64) -> PickScale {
        PickScale {
            tolerance_m: view.metres(tolerance_px),
            pixels_per_metre: view.pixels_per_metre,
        }
    }

    /// How far the pointer must travel before a press counts as a drag: half the pick
    /// tolerance, so that a click's jitter moves nothing and adds no undo step.
    fn drag_threshold_m(self) -> f64 {
        self.tolerance_m / 2.0
    }
}

/// What one event asks of the page.
#[derive(Debug, Clone, PartialEq)]
pub enum ToolOutcome {
    /// Nothing changed.
    None,
    /// Only what the tools show changed (a preview, the selected vertex): redraw.
    Preview,
    /// A new region's ring, counter-clockwise, not closed (to be validated by the page).
    Finished(Vec<[f64; 2]>),
    MoveVertex {
        region: usize,
        vertex: usize,
        to: [f64; 2],
    },
    /// A new vertex between `after` and the vertex that follows it.
    InsertVertex {
        region: usize,
        after: usize,
        at: [f64; 2],
    },
    DeleteVertex {
        region: usize,
        vertex: usize,
    },
    /// Every vertex of the region moved by `by` metres (east, north).
    MoveRegion {
        region: usize,
        by: [f64; 2],
    },
    DeleteRegion {
        region: usize,
    },
    MoveDepot {
        to: Point,
    },
    MoveLanding {
        to: Point,
    },
    /// The selected region changed (the page shows it in the region panel).
    Select(Option<usize>),
    /// Pan the view by `by_screen` CSS pixels `[right, down]` ([`View::panned`]).
    Pan {
        by_screen: [f64; 2],
    },
}

/// The selected region and, on it, the selected vertex (which Delete removes).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Selection {
    pub region: usize,
    pub vertex: Option<usize>,
}

/// What a gesture in progress looks like, for the canvas to draw over the map.
#[derive(Debug, Clone, PartialEq)]
pub enum ToolPreview {
    /// A polygon being drawn: its vertices so far and the pointer, where the next edge
    /// would go.
    Drawing {
        vertices: Vec<[f64; 2]>,
        cursor: Option<[f64; 2]>,
    },
    /// A rectangle or circle being dragged out.
    Shape {
        ring: Vec<[f64; 2]>,
    },
    /// An existing region as the drag leaves it, drawn in place of the region; `vertex`
    /// is the vertex being dragged (or inserted).
    Reshaped {
        region: usize,
        ring: Vec<[f64; 2]>,
        vertex: Option<usize>,
    },
    Depot {
        at: Point,
    },
    Landing {
        at: Point,
    },
}

/// What a press grabbed.
#[derive(Debug, Clone, PartialEq)]
enum Target {
    /// Empty ground (or anything, with Shift): a drag pans; `click` is what a release
    /// without dragging does.
    Pan {
        click: Click,
    },
    /// The corner or centre of a rectangle or circle being dragged out.
    Shape {
        tool: Tool,
    },
    /// A vertex of the selected region; `ring` is the region as it was at the press.
    Vertex {
        region: usize,
        vertex: usize,
        ring: Vec<[f64; 2]>,
    },
    /// The midpoint handle of the selected region's edge from vertex `after`.
    Midpoint {
        region: usize,
        after: usize,
        ring: Vec<[f64; 2]>,
    },
    Region {
        region: usize,
        ring: Vec<[f64; 2]>,
    },
    Depot {
        origin: Point,
    },
    Landing {
        origin: Point,
    },
}

/// What a press that did not drag does on release.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Click {
    Nothing,
    Deselect,
    AddVertex,
}

/// A press of the primary button until its release.
#[derive(Debug, Clone, PartialEq)]
struct Press {
    /// Where it went down; for a pan, the ground point that stays under the pointer.
    start: Point,
    current: Point,
    /// Whether the pointer has left the drag threshold around `start`.
    dragged: bool,
    target: Target,
}

impl Press {
    /// How far the pointer moved since the press, in metres `[east, north]`.
    fn offset(&self) -> [f64; 2] {
        [self.current.x - self.start.x, self.current.y - self.start.y]
    }
}

/// What lies under the pointer, in the order a press picks it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Hit {
    Vertex { region: usize, vertex: usize },
    Midpoint { region: usize, after: usize },
    Landing,
    Depot,
    Region(usize),
}

/// The tools' state: the current tool, the selection, the polygon being drawn and the
/// press in progress.
#[derive(Debug, Clone, Default)]
pub struct ToolState {
    tool: Tool,
    selection: Option<Selection>,
    /// The polygon tool's vertices so far, in the order clicked.
    drawing: Vec<[f64; 2]>,
    /// The pointer's last position while drawing a polygon.
    cursor: Option<[f64; 2]>,
    press: Option<Press>,
    /// The last polygon finished by clicks, in the order clicked, for
    /// [`ToolState::reopen_last_polygon`].
    last_polygon: Vec<[f64; 2]>,
    /// Where the last polygon was finished by a click: the rest of a double-click there
    /// must not start the next polygon.
    finished_at: Option<[f64; 2]>,
}

impl ToolState {
    pub fn new() -> ToolState {
        ToolState::default()
    }

    pub fn tool(&self) -> Tool {
        self.tool
    }

    /// Switches tool, abandoning any polygon being drawn and any press in progress; the
    /// selected region stays selected.
    pub fn set_tool(&mut self, tool: Tool) {
        self.tool = tool;
        self.press = None;
        self.drawing.clear();
        self.cursor = None;
        self.finished_at = None;
        if let Some(selection) = &mut self.selection {
            selection.vertex = None;
        }
    }

    pub fn selection(&self) -> Option<Selection> {
        self.selection
    }

    /// Selects `region` (or nothing), as when the page's region list is clicked or a new
    /// region is added.
    pub fn select(&mut self, region: Option<usize>) {
        self.selection = region.map(|region| Selection {
            region,
            vertex: None,
        });
    }

    /// Whether a gesture is under way (a polygon being drawn or a button held), during
    /// which the page should keep Escape, Enter and Backspace for the tools.
    #[cfg(test)]
    pub fn is_busy(&self) -> bool {
        self.press.is_some() || !self.drawing.is_empty()
    }

    /// Puts the last polygon finished by clicks back in the polygon tool, in the order it
    /// was clicked, so that the user can mend a ring the page refused (Backspace, then
    /// click on).
    pub fn reopen_last_polygon(&mut self) {
        if self.last_polygon.is_empty() {
            return;
        }
        self.set_tool(Tool::Polygon);
        self.drawing = std::mem::take(&mut self.last_polygon);
        self.cursor = self.drawing.last().copied();
    }

    /// Feeds one event through the current tool.
    pub fn handle(
        &mut self,
        event: ToolEvent,
        map: &MapShapes<'_>,
        scale: PickScale,
    ) -> ToolOutcome {
        self.forget_stale(map);
        match event {
            ToolEvent::PointerDown { at, shift } => self.pointer_down(at, shift, map, scale),
            ToolEvent::PointerMove { at } => self.pointer_move(at, scale),
            ToolEvent::PointerUp { at } => self.pointer_up(at, scale),
            ToolEvent::DoubleClick { at } => self.double_click(at, scale),
            ToolEvent::Key(key) => self.key(key),
        }
    }

    /// What the gesture in progress looks like, if anything is to be drawn.
    pub fn preview(&self) -> Option<ToolPreview> {
        if let Some(press) = self.press.as_ref().filter(|press| press.dragged) {
            let [dx, dy] = press.offset();
            let shifted = |p: [f64; 2]| [p[0] + dx, p[1] + dy];
            let preview = match &press.target {
                Target::Pan { .. } => None,
                Target::Shape { tool } => Some(ToolPreview::Shape {
                    ring: shape_ring(*tool, press.start, press.current),
                }),
                Target::Vertex {
                    region,
                    vertex,
                    ring,
                } => {
                    let mut ring = ring.clone();
                    if let Some(p) = ring.get_mut(*vertex) {
                        *p = shifted(*p);
                    }
                    Some(ToolPreview::Reshaped {
                        region: *region,
                        ring,
                        vertex: Some(*vertex),
                    })
                }
                Target::Midpoint {
                    region,
                    after,
                    ring,
                } => midpoint_of_edge(ring, *after).map(|mid| {
                    let mut ring = ring.clone();
                    ring.insert(*after + 1, shifted(mid));
                    ToolPreview::Reshaped {
                        region: *region,
                        ring,
                        vertex: Some(*after + 1),
                    }
                }),
                Target::Region { region, ring } => Some(ToolPreview::Reshaped {
                    region: *region,
                    ring: ring.iter().map(|&p| shifted(p)).collect(),
                    vertex: None,
                }),
                Target::Depot { origin } => Some(ToolPreview::Depot {
                    at: Point::new(origin.x + dx, origin.y + dy),
                }),
                Target::Landing { origin } => Some(ToolPreview::Landing {
                    at: Point::new(origin.x + dx, origin.y + dy),
                }),
            };
            if preview.is_some() {
                return preview;
            }
        }
        (!self.drawing.is_empty()).then(|| ToolPreview::Drawing {
            vertices: self.drawing.clone(),
            cursor: self.cursor,
        })
    }

    /// The CSS cursor for the pointer at `at`: what a press there would do.
    pub fn cursor(&self, at: Point, map: &MapShapes<'_>, scale: PickScale) -> &'static str {
        if let Some(press) = &self.press {
            return match press.target {
                Target::Pan { .. } if press.dragged => "grabbing",
                Target::Pan { .. } | Target::Shape { .. } => "crosshair",
                _ => "grabbing",
            };
        }
        match self.tool {
            Tool::Select => match self.hit(at, map, scale) {
                Some(Hit::Region(_)) => "move",
                Some(_) => "pointer",
                None => "grab",
            },
            Tool::Polygon | Tool::Rectangle | Tool::Circle => "crosshair",
        }
    }

    /// Drops a selection or a press whose region the document no longer has (after an
    /// undo or a deletion elsewhere).
    fn forget_stale(&mut self, map: &MapShapes<'_>) {
        if let Some(selection) = self.selection {
            match map.regions.get(selection.region) {
                None => self.selection = None,
                Some(ring) if selection.vertex.is_some_and(|vertex| vertex >= ring.len()) => {
                    self.selection = Some(Selection {
                        vertex: None,
                        ..selection
                    });
                }
                Some(_) => {}
            }
        }
        let stale_press = self
            .press
            .as_ref()
            .is_some_and(|press| match &press.target {
                Target::Vertex { region, ring, .. }
                | Target::Midpoint { region, ring, .. }
                | Target::Region { region, ring } => map.regions.get(*region) != Some(ring),
                _ => false,
            });
        if stale_press {
            self.press = None;
        }
    }

    fn pointer_down(
        &mut self,
        at: Point,
        shift: bool,
        map: &MapShapes<'_>,
        scale: PickScale,
    ) -> ToolOutcome {
        // A press whose release was lost (outside the window) is abandoned, not applied.
        let abandoned = self.press.take().is_some();
        let (target, outcome) = if shift {
            (
                Target::Pan {
                    click: Click::Nothing,
                },
                ToolOutcome::None,
            )
        } else {
            match self.tool {
                Tool::Select => self.select_press(at, map, scale),
                Tool::Polygon => (
                    Target::Pan {
                        click: Click::AddVertex,
                    },
                    ToolOutcome::None,
                ),
                Tool::Rectangle | Tool::Circle => {
                    (Target::Shape { tool: self.tool }, ToolOutcome::None)
                }
            }
        };
        self.press = Some(Press {
            start: at,
            current: at,
            dragged: false,
            target,
        });
        match outcome {
            ToolOutcome::None if abandoned => ToolOutcome::Preview,
            outcome => outcome,
        }
    }

    /// What a press at `at` in the select tool grabs, and the selection change it makes.
    fn select_press(
        &mut self,
        at: Point,
        map: &MapShapes<'_>,
        scale: PickScale,
    ) -> (Target, ToolOutcome) {
        let ring_of = |region: usize| map.regions.get(region).cloned().unwrap_or_default();
        match self.hit(at, map, scale) {
            Some(Hit::Vertex { region, vertex }) => {
                self.selection = Some(Selection {
                    region,
                    vertex: Some(vertex),
                });
                let ring = ring_of(region);
                (
                    Target::Vertex {
                        region,
                        vertex,
                        ring,
                    },
                    ToolOutcome::Preview,
                )
            }
            Some(Hit::Midpoint { region, after }) => {
                let ring = ring_of(region);
                (
                    Target::Midpoint {
                        region,
                        after,
                        ring,
                    },
                    ToolOutcome::None,
                )
            }
            Some(Hit::Landing) => (
                Target::Landing {
                    origin: map.landing.unwrap_or(map.depot),
                },
                ToolOutcome::None,
            ),
            Some(Hit::Depot) => (Target::Depot { origin: map.depot }, ToolOutcome::None),
            Some(Hit::Region(region)) => {
                let outcome = match self.selection {
                    Some(selection) if selection.region == region => {
                        if selection.vertex.is_some() {
                            self.selection = Some(Selection {
                                region,
                                vertex: None,
                            });
                            ToolOutcome::Preview
                        } else {
                            ToolOutcome::None
                        }
                    }
                    _ => {
                        self.select(Some(region));
                        ToolOutcome::Select(Some(region))
                    }
                };
                let ring = ring_of(region);
                (Target::Region { region, ring }, outcome)
            }
            None => (
                Target::Pan {
                    click: Click::Deselect,
                },
                ToolOutcome::None,
            ),
        }
    }

    fn pointer_move(&mut self, at: Point, scale: PickScale) -> ToolOutcome {
        let drawing = self.tool == Tool::Polygon && !self.drawing.is_empty();
        if drawing {
            self.cursor = Some([at.x, at.y]);
        }
        let Some(press) = &mut self.press else {
            return if drawing {
                ToolOutcome::Preview
            } else {
                ToolOutcome::None
            };
        };
        press.current = at;
        if !press.dragged && press.start.distance(at) > scale.drag_threshold_m() {
            press.dragged = true;
        }
        if !press.dragged {
            return if drawing {
                ToolOutcome::Preview
            } else {
                ToolOutcome::None
            };
        }
        match press.target {
            Target::Pan { .. } => pan_outcome(press.start, at, scale),
            _ => ToolOutcome::Preview,
        }
    }

    fn pointer_up(&mut self, at: Point, scale: PickScale) -> ToolOutcome {
        let Some(mut press) = self.press.take() else {
            return ToolOutcome::None;
        };
        press.current = at;
        if press.start.distance(at) > scale.drag_threshold_m() {
            press.dragged = true;
        }
        let [dx, dy] = press.offset();
        let dragged = press.dragged;
        match press.target {
            Target::Pan { click } if !dragged => match click {
                Click::Nothing => ToolOutcome::None,
                Click::Deselect if self.selection.is_some() => {
                    self.selection = None;
                    ToolOutcome::Select(None)
                }
                Click::Deselect => ToolOutcome::None,
                Click::AddVertex => self.add_vertex([at.x, at.y], scale),
            },
            // The moves have panned the view all along; only a last step may be left.
            Target::Pan { .. } => match pan_outcome(press.start, at, scale) {
                ToolOutcome::Pan {
                    by_screen: [0.0, 0.0],
                } => ToolOutcome::None,
                outcome => outcome,
            },
            Target::Shape { .. } if !dragged => ToolOutcome::None,
            Target::Shape { tool } => ToolOutcome::Finished(shape_ring(tool, press.start, at)),
            Target::Vertex { .. } if !dragged => ToolOutcome::None,
            Target::Vertex {
                region,
                vertex,
                ring,
            } => match ring.get(vertex) {
                Some(&[x, y]) => ToolOutcome::MoveVertex {
                    region,
                    vertex,
                    to: [x + dx, y + dy],
                },
                None => ToolOutcome::Preview,
            },
            Target::Midpoint {
                region,
                after,
                ring,
            } => match midpoint_of_edge(&ring, after) {
                Some([x, y]) => {
                    // A click inserts at the midpoint itself, a drag where it was dropped.
                    let at = if dragged { [x + dx, y + dy] } else { [x, y] };
                    self.selection = Some(Selection {
                        region,
                        vertex: Some(after + 1),
                    });
                    ToolOutcome::InsertVertex { region, after, at }
                }
                None => ToolOutcome::Preview,
            },
            Target::Region { .. } if !dragged => ToolOutcome::None,
            Target::Region { region, .. } => ToolOutcome::MoveRegion {
                region,
                by: [dx, dy],
            },
            Target::Depot { .. } | Target::Landing { .. } if !dragged => ToolOutcome::None,
            Target::Depot { origin } => ToolOutcome::MoveDepot {
                to: Point::new(origin.x + dx, origin.y + dy),
            },
            Target::Landing { origin } => ToolOutcome::MoveLanding {
                to: Point::new(origin.x + dx, origin.y + dy),
            },
        }
    }

    fn double_click(&mut self, at: Point, scale: PickScale) -> ToolOutcome {
        if self.tool != Tool::Polygon {
            return ToolOutcome::None;
        }
        if self.drawing.is_empty() {
            // The tail of the double-click that closed the last polygon on its first vertex.
            self.finished_at = None;
            return ToolOutcome::None;
        }
        // The double-click's own clicks have already placed its vertex; a double-click
        // elsewhere (the clicks came too fast to be reported) places one here.
        let outcome = match self.add_vertex([at.x, at.y], scale) {
            ToolOutcome::Finished(ring) => ToolOutcome::Finished(ring),
            _ => self.finish_polygon(),
        };
        // No click follows a double-click: the next click starts the next polygon.
        self.finished_at = None;
        outcome
    }

    /// The polygon tool's click at `at`.
    fn add_vertex(&mut self, at: [f64; 2], scale: PickScale) -> ToolOutcome {
        let near = |p: [f64; 2]| distance(p, at) <= scale.tolerance_m;
        if self.drawing.is_empty() && self.finished_at.is_some_and(near) {
            // The second click of a double-click that closed a polygon.
            self.finished_at = None;
            return ToolOutcome::None;
        }
        self.finished_at = None;
        if self.drawing.last().copied().is_some_and(near) {
            // A second click on the last vertex (a double-click's) adds no empty edge.
            return ToolOutcome::None;
        }
        if self.drawing.len() >= 3 && self.drawing.first().copied().is_some_and(near) {
            let outcome = self.finish_polygon();
            self.finished_at = Some(at);
            return outcome;
        }
        self.drawing.push(at);
        self.cursor = Some(at);
        ToolOutcome::Preview
    }

    /// Ends the polygon being drawn, if it has a ring's three vertices.
    fn finish_polygon(&mut self) -> ToolOutcome {
        if self.drawing.len() < 3 {
            return ToolOutcome::None;
        }
        let ring = counter_clockwise(&self.drawing);
        self.last_polygon = std::mem::take(&mut self.drawing);
        self.cursor = None;
        ToolOutcome::Finished(ring)
    }

    fn key(&mut self, key: Key) -> ToolOutcome {
        match (self.tool, key) {
            (_, Key::Escape) => self.escape(),
            (Tool::Polygon, Key::Enter) => self.finish_polygon(),
            (Tool::Polygon, Key::Backspace | Key::Delete) => {
                if self.drawing.pop().is_some() {
                    ToolOutcome::Preview
                } else {
                    ToolOutcome::None
                }
            }
            // Backspace too: it is the key labelled "delete" on a Mac.
            (Tool::Select, Key::Backspace | Key::Delete) if self.press.is_none() => {
                match self.selection {
                    Some(Selection {
                        region,
                        vertex: Some(vertex),
                    }) => {
                        self.selection = Some(Selection {
                            region,
                            vertex: None,
                        });
                        ToolOutcome::DeleteVertex { region, vertex }
                    }
                    Some(Selection {
                        region,
                        vertex: None,
                    }) => {
                        self.selection = None;
                        ToolOutcome::DeleteRegion { region }
                    }
                    None => ToolOutcome::None,
                }
            }
            _ => ToolOutcome::None,
        }
    }

    /// Escape cancels the innermost thing under way: a press, then the polygon being
    /// drawn, then the selected vertex, then the selected region.
    fn escape(&mut self) -> ToolOutcome {
        let had_press = self.press.take().is_some();
        if self.tool == Tool::Polygon && !self.drawing.is_empty() {
            self.drawing.clear();
            self.cursor = None;
            return ToolOutcome::Preview;
        }
        if had_press {
            return ToolOutcome::Preview;
        }
        match self.selection {
            Some(selection) if selection.vertex.is_some() => {
                self.selection = Some(Selection {
                    vertex: None,
                    ..selection
                });
                ToolOutcome::Preview
            }
            Some(_) => {
                self.selection = None;
                ToolOutcome::Select(None)
            }
            None => ToolOutcome::None,
        }
    }

    /// What a press at `at` would grab in the select tool: the selected region's handles
    /// first (they are drawn on top), then the landing site and the depot, then the
    /// topmost region whose inside or outline is within the tolerance.
    fn hit(&self, at: Point, map: &MapShapes<'_>, scale: PickScale) -> Option<Hit> {
        let p = [at.x, at.y];
        let tolerance = scale.tolerance_m;
        if let Some(selection) = self.selection {
            if let Some(ring) = map.regions.get(selection.region) {
                if let Some(vertex) = nearest_within(ring.iter().copied(), p, tolerance) {
                    return Some(Hit::Vertex {
                        region: selection.region,
                        vertex,
                    });
                }
                if let Some(after) = nearest_within(edge_midpoints(ring), p, tolerance) {
                    return Some(Hit::Midpoint {
                        region: selection.region,
                        after,
                    });
                }
            }
        }
        if map
            .landing
            .is_some_and(|landing| landing.distance(at) <= tolerance)
        {
            return Some(Hit::Landing);
        }
        if map.depot.distance(at) <= tolerance {
            return Some(Hit::Depot);
        }
        map.regions
            .iter()
            .rposition(|ring| {
                ring.len() >= 3
                    && (point_in_ring(p, ring) || distance_to_ring(p, ring) <= tolerance)
            })
            .map(Hit::Region)
    }
}

/// The pan that brings the ground point `anchor` back under the pointer, which is over
/// `at` (both in the view the pointer's position was converted with).
fn pan_outcome(anchor: Point, at: Point, scale: PickScale) -> ToolOutcome {
    let by_screen = [
        (at.x - anchor.x) * scale.pixels_per_metre,
        (anchor.y - at.y) * scale.pixels_per_metre,
    ];
    if by_screen.iter().all(|d| d.is_finite()) {
        ToolOutcome::Pan { by_screen }
    } else {
        ToolOutcome::None
    }
}

/// The ring that the rectangle or circle tool makes of a drag from `start` to `end`.
fn shape_ring(tool: Tool, start: Point, end: Point) -> Vec<[f64; 2]> {
    match tool {
        Tool::Circle => circle_ring(start, start.distance(end)),
        _ => rectangle_ring(start, end),
    }
}

/// The axis-aligned rectangle with opposite corners `a` and `b`, counter-clockwise from
/// its south-west corner.
pub fn rectangle_ring(a: Point, b: Point) -> Vec<[f64; 2]> {
    let (west, east) = (a.x.min(b.x), a.x.max(b.x));
    let (south, north) = (a.y.min(b.y), a.y.max(b.y));
    vec![[west, south], [east, south], [east, north], [west, north]]
}

/// The regular [`CIRCLE_VERTICES`]-gon inscribed in the circle of `radius` around
/// `centre`, counter-clockwise from due east.
pub fn circle_ring(centre: Point, radius: f64) -> Vec<[f64; 2]> {
    (0..CIRCLE_VERTICES)
        .map(|k| {
            let angle = std::f64::consts::TAU * k as f64 / CIRCLE_VERTICES as f64;
            [
                centre.x + radius * angle.cos(),
                centre.y + radius * angle.sin(),
            ]
        })
        .collect()
}

/// The midpoint of each edge of a ring, edge `k` running from vertex `k` to the next (the
/// last back to the first); a ring of fewer than 3 vertices has no edges to split.
pub fn edge_midpoints(ring: &[[f64; 2]]) -> Vec<[f64; 2]> {
    if ring.len() < 3 {
        return Vec::new();
    }
    (0..ring.len())
        .filter_map(|k| midpoint_of_edge(ring, k))
        .collect()
}

/// The midpoint of the ring's edge from vertex `k` to the next.
fn midpoint_of_edge(ring: &[[f64; 2]], k: usize) -> Option<[f64; 2]> {
    let a = *ring.get(k)?;
    let b = *ring.get((k + 1) % ring.len())?;
    Some([(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0])
}

fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    Point::new(a[0], a[1]).distance(Point::new(b[0], b[1]))
}

/// The index of the point nearest to `p` among those within `tolerance` of it.
fn nearest_within(
    points: impl IntoIterator<Item = [f64; 2]>,
    p: [f64; 2],
    tolerance: f64,
) -> Option<usize> {
    points
        .into_iter()
        .enumerate()
        .map(|(k, q)| (k, distance(p, q)))
        .filter(|&(_, d)| d <= tolerance)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(k, _)| k)
}

/// Whether `p` lies inside the ring, by the even-odd rule (a ray cast east), so that it
/// holds for either orientation and for a ring the page has not validated yet.
pub fn point_in_ring(p: [f64; 2], ring: &[[f64; 2]]) -> bool {
    let n = ring.len();
    let mut inside = false;
    for k in 0..n {
        let a = ring[k];
        let b = ring[(k + n - 1) % n];
        // The edge straddles the ray's line (half-open, so a vertex on it counts once).
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let crossing_x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
            if p[0] < crossing_x {
                inside = !inside;
            }
        }
    }
    inside
}

/// The distance from `p` to the closed segment from `a` to `b`.
pub fn distance_to_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let length2 = dx * dx + dy * dy;
    let t = if length2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / length2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    distance(p, [a[0] + t * dx, a[1] + t * dy])
}

/// The distance from `p` to the ring's outline (infinite for an empty ring).
pub fn distance_to_ring(p: [f64; 2], ring: &[[f64; 2]]) -> f64 {
    let n = ring.len();
    (0..n)
        .map(|k| distance_to_segment(p, ring[k], ring[(k + 1) % n]))
        .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// One metre of tolerance at 10 pixels per metre.
    const SCALE: PickScale = PickScale {
        tolerance_m: 1.0,
        pixels_per_metre: 10.0,
    };

    fn pt(x: f64, y: f64) -> Point {
        Point::new(x, y)
    }

    fn square(west: f64, south: f64, side: f64) -> Vec<[f64; 2]> {
        vec![
            [west, south],
            [west + side, south],
            [west + side, south + side],
            [west, south + side],
        ]
    }

    /// Two overlapping squares (region 1 drawn over region 0), the depot at the origin and
    /// the landing site at (50, 50).
    fn regions() -> Vec<Vec<[f64; 2]>> {
        vec![square(10.0, 10.0, 20.0), square(20.0, 20.0, 20.0)]
    }

    fn map(regions: &[Vec<[f64; 2]>]) -> MapShapes<'_> {
        MapShapes {
            regions,
            depot: Point::ORIGIN,
            landing: Some(pt(50.0, 50.0)),
        }
    }

    /// Feeds events, returning every outcome.
    fn feed(
        tools: &mut ToolState,
        map: &MapShapes<'_>,
        events: impl IntoIterator<Item = ToolEvent>,
    ) -> Vec<ToolOutcome> {
        events
            .into_iter()
            .map(|event| tools.handle(event, map, SCALE))
            .collect()
    }

    fn down(x: f64, y: f64) -> ToolEvent {
        ToolEvent::PointerDown {
            at: pt(x, y),
            shift: false,
        }
    }

    fn shift_down(x: f64, y: f64) -> ToolEvent {
        ToolEvent::PointerDown {
            at: pt(x, y),
            shift: true,
        }
    }

    fn moved(x: f64, y: f64) -> ToolEvent {
        ToolEvent::PointerMove { at: pt(x, y) }
    }

    fn up(x: f64, y: f64) -> ToolEvent {
        ToolEvent::PointerUp { at: pt(x, y) }
    }

    fn click(x: f64, y: f64) -> [ToolEvent; 2] {
        [down(x, y), up(x, y)]
    }

    fn key(key: Key) -> ToolEvent {
        ToolEvent::Key(key)
    }

    /// The outcomes that would change the document (or the view, or the selection).
    fn edits(outcomes: Vec<ToolOutcome>) -> Vec<ToolOutcome> {
        outcomes
            .into_iter()
            .filter(|o| !matches!(o, ToolOutcome::None | ToolOutcome::Preview))
            .collect()
    }

    fn polygon_tool() -> ToolState {
        let mut tools = ToolState::new();
        tools.set_tool(Tool::Polygon);
        tools
    }

    fn clicks(points: &[(f64, f64)]) -> Vec<ToolEvent> {
        points.iter().flat_map(|&(x, y)| click(x, y)).collect()
    }

    #[test]
    fn polygon_by_clicks_and_a_double_click_gives_one_counter_clockwise_ring() {
        let (regions, mut tools) = (regions(), polygon_tool());
        let map = map(&regions);
        // Clockwise clicks; the double-click's two clicks land on the last vertex.
        let mut events = clicks(&[(0.0, 0.0), (0.0, 10.0), (10.0, 10.0)]);
        events.extend(click(10.0, 0.0));
        events.extend(click(10.0, 0.0));
        events.push(ToolEvent::DoubleClick { at: pt(10.0, 0.0) });
        let outcomes = edits(feed(&mut tools, &map, events));
        let expected = vec![[10.0, 0.0], [10.0, 10.0], [0.0, 10.0], [0.0, 0.0]];
        assert_eq!(outcomes, vec![ToolOutcome::Finished(expected)]);
        assert_eq!(tools.preview(), None);
        assert!(!tools.is_busy());
    }

    #[test]
    fn enter_finishes_a_polygon_once_it_has_three_vertices() {
        let (regions, mut tools) = (regions(), polygon_tool());
        let map = map(&regions);
        feed(&mut tools, &map, clicks(&[(0.0, 0.0), (10.0, 0.0)]));
        assert_eq!(
            tools.handle(key(Key::Enter), &map, SCALE),
            ToolOutcome::None
        );
        feed(&mut tools, &map, clicks(&[(10.0, 10.0)]));
        assert_eq!(
            tools.handle(key(Key::Enter), &map, SCALE),
            ToolOutcome::Finished(vec![[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]])
        );
    }

    #[test]
    fn escape_cancels_the_polygon_being_drawn() {
        let (regions, mut tools) = (regions(), polygon_tool());
        let map = map(&regions);
        feed(
            &mut tools,
            &map,
            clicks(&[(0.0, 0.0), (10.0, 0.0), (10.0, 10.0)]),
        );
        assert!(tools.is_busy());
        assert_eq!(
            tools.handle(key(Key::Escape), &map, SCALE),
            ToolOutcome::Preview
        );
        assert_eq!(tools.preview(), None);
        assert_eq!(
            tools.handle(key(Key::Enter), &map, SCALE),
            ToolOutcome::None
        );
    }

    #[test]
    fn backspace_removes_the_last_vertex_and_the_preview_follows_the_pointer() {
        let (regions, mut tools) = (regions(), polygon_tool());
        let map = map(&regions);
        feed(
            &mut tools,
            &map,
            clicks(&[(0.0, 0.0), (10.0, 0.0), (99.0, 99.0)]),
        );
        assert_eq!(
            tools.handle(key(Key::Backspace), &map, SCALE),
            ToolOutcome::Preview
        );
        assert_eq!(
            tools.handle(moved(4.0, 8.0), &map, SCALE),
            ToolOutcome::Preview
        );
        assert_eq!(
            tools.preview(),
            Some(ToolPreview::Drawing {
                vertices: vec![[0.0, 0.0], [10.0, 0.0]],
                cursor: Some([4.0, 8.0]),
            })
        );
        feed(&mut tools, &map, clicks(&[(10.0, 10.0)]));
        assert_eq!(
            tools.handle(key(Key::Enter), &map, SCALE),
            ToolOutcome::Finished(vec![[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]])
        );
    }

    #[test]
    fn a_click_on_the_first_vertex_closes_the_polygon_and_the_double_click_tail_is_ignored() {
        let (regions, mut tools) = (regions(), polygon_tool());
        let map = map(&regions);
        let mut events = clicks(&[(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.3, 0.2)]);
        // Had the user double-clicked on the first vertex, the tail follows.
        events.extend(click(0.3, 0.2));
        events.push(ToolEvent::DoubleClick { at: pt(0.3, 0.2) });
        let outcomes = edits(feed(&mut tools, &map, events));
        assert_eq!(
            outcomes,
            vec![ToolOutcome::Finished(vec![
                [0.0, 0.0],
                [10.0, 0.0],
                [10.0, 10.0]
            ])]
        );
        assert!(!tools.is_busy(), "no new polygon was started");
    }

    #[test]
    fn a_refused_polygon_can_be_reopened_in_the_order_it_was_clicked() {
        let (regions, mut tools) = (regions(), polygon_tool());
        let map = map(&regions);
        feed(
            &mut tools,
            &map,
            clicks(&[(0.0, 0.0), (0.0, 10.0), (10.0, 10.0)]),
        );
        tools.handle(key(Key::Enter), &map, SCALE);
        tools.reopen_last_polygon();
        assert_eq!(
            tools.preview(),
            Some(ToolPreview::Drawing {
                vertices: vec![[0.0, 0.0], [0.0, 10.0], [10.0, 10.0]],
                cursor: Some([10.0, 10.0]),
            })
        );
    }

    #[test]
    fn a_drag_in_the_polygon_tool_pans_instead_of_adding_a_vertex() {
        let (regions, mut tools) = (regions(), polygon_tool());
        let map = map(&regions);
        feed(&mut tools, &map, clicks(&[(0.0, 0.0)]));
        let outcomes = feed(&mut tools, &map, [down(5.0, 5.0), moved(7.0, 4.0)]);
        assert_eq!(
            outcomes[1],
            ToolOutcome::Pan {
                by_screen: [20.0, 10.0]
            }
        );
        // The page panned: the anchor (5, 5) is under the pointer again.
        assert_eq!(tools.handle(up(5.0, 5.0), &map, SCALE), ToolOutcome::None);
        match tools.preview() {
            Some(ToolPreview::Drawing { vertices, .. }) => assert_eq!(vertices, vec![[0.0, 0.0]]),
            other => panic!("expected the drawing, got {other:?}"),
        }
    }

    #[test]
    fn a_rectangle_dragged_either_way_gives_four_counter_clockwise_vertices() {
        let regions = regions();
        let map = map(&regions);
        let mut tools = ToolState::new();
        tools.set_tool(Tool::Rectangle);
        let outcomes = feed(&mut tools, &map, [down(60.0, 80.0), moved(50.0, 75.0)]);
        assert_eq!(outcomes, vec![ToolOutcome::None, ToolOutcome::Preview]);
        assert_eq!(
            tools.preview(),
            Some(ToolPreview::Shape {
                ring: rectangle_ring(pt(60.0, 80.0), pt(50.0, 75.0))
            })
        );
        let ring = match tools.handle(up(40.0, 70.0), &map, SCALE) {
            ToolOutcome::Finished(ring) => ring,
            other => panic!("expected a ring, got {other:?}"),
        };
        assert_eq!(
            ring,
            vec![[40.0, 70.0], [60.0, 70.0], [60.0, 80.0], [40.0, 80.0]]
        );
        assert!(sward_core::shape::is_counter_clockwise(&ring));
        assert_eq!(tools.preview(), None);
        // A click without a drag draws nothing.
        assert!(edits(feed(&mut tools, &map, click(45.0, 45.0))).is_empty());
    }

    #[test]
    fn a_circle_dragged_from_its_centre_is_a_regular_ring_of_that_radius() {
        let regions = regions();
        let map = map(&regions);
        let mut tools = ToolState::new();
        tools.set_tool(Tool::Circle);
        let outcomes = edits(feed(
            &mut tools,
            &map,
            [down(100.0, -50.0), moved(103.0, -46.0), up(106.0, -42.0)],
        ));
        let [ToolOutcome::Finished(ring)] = outcomes.as_slice() else {
            panic!("expected one ring, got {outcomes:?}");
        };
        assert_eq!(ring.len(), CIRCLE_VERTICES);
        assert!(sward_core::shape::is_counter_clockwise(ring));
        for p in ring {
            assert!((distance(*p, [100.0, -50.0]) - 10.0).abs() < 1e-9);
        }
        let side = distance(ring[0], ring[1]);
        for k in 0..ring.len() {
            let next = ring[(k + 1) % ring.len()];
            assert!((distance(ring[k], next) - side).abs() < 1e-9);
        }
    }

    #[test]
    fn a_press_selects_the_topmost_region_under_the_pointer_and_empty_ground_deselects() {
        let regions = regions();
        let map = map(&regions);
        let mut tools = ToolState::new();
        // (25, 25) is inside both squares: the later one is drawn on top.
        assert_eq!(
            edits(feed(&mut tools, &map, click(25.0, 25.0))),
            vec![ToolOutcome::Select(Some(1))]
        );
        assert_eq!(
            edits(feed(&mut tools, &map, click(12.0, 12.0))),
            vec![ToolOutcome::Select(Some(0))]
        );
        // Just outside the outline, within the tolerance, still picks it.
        assert_eq!(
            edits(feed(&mut tools, &map, click(40.5, 35.0))),
            vec![ToolOutcome::Select(Some(1))]
        );
        assert_eq!(
            edits(feed(&mut tools, &map, click(-30.0, -30.0))),
            vec![ToolOutcome::Select(None)]
        );
        assert_eq!(tools.selection(), None);
    }

    #[test]
    fn a_vertex_drag_previews_while_it_moves_and_gives_one_move_vertex_on_release() {
        let regions = regions();
        let map = map(&regions);
        let mut tools = ToolState::new();
        tools.select(Some(0));
        // Grabbed half a metre off the vertex (30, 30): the vertex keeps that offset.
        let outcomes = feed(
            &mut tools,
            &map,
            [down(30.5, 30.0), moved(32.5, 31.0), moved(35.5, 33.0)],
        );
        assert!(edits(outcomes).is_empty());
        assert_eq!(
            tools.selection(),
            Some(Selection {
                region: 0,
                vertex: Some(2)
            })
        );
        assert_eq!(
            tools.preview(),
            Some(ToolPreview::Reshaped {
                region: 0,
                ring: vec![[10.0, 10.0], [30.0, 10.0], [35.0, 33.0], [10.0, 30.0]],
                vertex: Some(2),
            })
        );
        assert_eq!(
            tools.handle(up(36.5, 34.0), &map, SCALE),
            ToolOutcome::MoveVertex {
                region: 0,
                vertex: 2,
                to: [36.0, 34.0]
            }
        );
        assert_eq!(tools.preview(), None);
    }

    #[test]
    fn an_edge_midpoint_handle_inserts_a_vertex_where_it_is_clicked_or_dropped() {
        let regions = regions();
        let map = map(&regions);
        let mut tools = ToolState::new();
        tools.select(Some(0));
        // The south edge's midpoint is (20, 10).
        assert_eq!(
            edits(feed(&mut tools, &map, click(20.2, 10.1))),
            vec![ToolOutcome::InsertVertex {
                region: 0,
                after: 0,
                at: [20.0, 10.0]
            }]
        );
        assert_eq!(
            tools.selection(),
            Some(Selection {
                region: 0,
                vertex: Some(1)
            })
        );
        // Dragged from the west edge's midpoint (10, 20) out to the west.
        tools.select(Some(0));
        let outcomes = feed(&mut tools, &map, [down(10.0, 20.0), moved(5.0, 20.0)]);
        assert!(edits(outcomes).is_empty());
        assert!(matches!(
            tools.preview(),
            Some(ToolPreview::Reshaped { ref ring, vertex: Some(4), .. }) if ring.len() == 5
        ));
        assert_eq!(
            tools.handle(up(2.0, 21.0), &map, SCALE),
            ToolOutcome::InsertVertex {
                region: 0,
                after: 3,
                at: [2.0, 21.0]
            }
        );
    }

    #[test]
    fn delete_removes_the_selected_vertex_then_the_selected_region() {
        let regions = regions();
        let map = map(&regions);
        let mut tools = ToolState::new();
        assert_eq!(
            tools.handle(key(Key::Delete), &map, SCALE),
            ToolOutcome::None
        );
        tools.select(Some(1));
        feed(&mut tools, &map, click(40.0, 40.0));
        assert_eq!(
            tools.handle(key(Key::Delete), &map, SCALE),
            ToolOutcome::DeleteVertex {
                region: 1,
                vertex: 2
            }
        );
        assert_eq!(
            tools.handle(key(Key::Backspace), &map, SCALE),
            ToolOutcome::DeleteRegion { region: 1 }
        );
        assert_eq!(tools.selection(), None);
    }

    #[test]
    fn dragging_a_region_gives_one_move_region_by_the_drag() {
        let regions = regions();
        let map = map(&regions);
        let mut tools = ToolState::new();
        let outcomes = feed(
            &mut tools,
            &map,
            [down(15.0, 15.0), moved(16.0, 17.0), moved(18.0, 19.0)],
        );
        assert_eq!(edits(outcomes), vec![ToolOutcome::Select(Some(0))]);
        assert_eq!(
            tools.preview(),
            Some(ToolPreview::Reshaped {
                region: 0,
                ring: square(13.0, 14.0, 20.0),
                vertex: None
            })
        );
        assert_eq!(
            tools.handle(up(20.0, 12.0), &map, SCALE),
            ToolOutcome::MoveRegion {
                region: 0,
                by: [5.0, -3.0]
            }
        );
    }

    #[test]
    fn the_depot_and_the_landing_site_are_dragged_to_where_they_are_dropped() {
        let regions = regions();
        let map = map(&regions);
        let mut tools = ToolState::new();
        feed(&mut tools, &map, [down(0.2, -0.3), moved(-5.0, -5.0)]);
        assert!(matches!(tools.preview(), Some(ToolPreview::Depot { .. })));
        assert_eq!(
            tools.handle(up(-9.8, 4.7), &map, SCALE),
            ToolOutcome::MoveDepot { to: pt(-10.0, 5.0) }
        );
        let outcomes = edits(feed(
            &mut tools,
            &map,
            [down(50.0, 50.0), moved(55.0, 52.0), up(60.0, 45.0)],
        ));
        assert_eq!(
            outcomes,
            vec![ToolOutcome::MoveLanding { to: pt(60.0, 45.0) }]
        );
        // A click on a marker moves nothing.
        assert!(edits(feed(&mut tools, &map, click(50.0, 50.0))).is_empty());
    }

    #[test]
    fn a_drag_on_empty_ground_pans_and_keeps_the_selection() {
        let regions = regions();
        let map = map(&regions);
        let mut tools = ToolState::new();
        tools.select(Some(0));
        // The pointer moves 3 m east and 2 m north in the view it started in: the view
        // pans 30 px right and 20 px up; the next move is relative to the panned view.
        let outcomes = feed(
            &mut tools,
            &map,
            [
                down(-20.0, -20.0),
                moved(-17.0, -18.0),
                moved(-19.0, -20.0),
                up(-20.0, -20.0),
            ],
        );
        assert_eq!(
            edits(outcomes),
            vec![
                ToolOutcome::Pan {
                    by_screen: [30.0, -20.0]
                },
                ToolOutcome::Pan {
                    by_screen: [10.0, 0.0]
                },
            ]
        );
        assert_eq!(tools.selection().map(|s| s.region), Some(0));
        // With Shift, a drag over a region pans too and selects nothing.
        let outcomes = feed(
            &mut tools,
            &map,
            [shift_down(25.0, 25.0), moved(26.0, 25.0), up(25.0, 25.0)],
        );
        assert_eq!(
            edits(outcomes),
            vec![ToolOutcome::Pan {
                by_screen: [10.0, 0.0]
            }]
        );
        assert_eq!(tools.selection().map(|s| s.region), Some(0));
    }

    #[test]
    fn escape_cancels_a_drag_then_clears_the_selection() {
        let regions = regions();
        let map = map(&regions);
        let mut tools = ToolState::new();
        feed(&mut tools, &map, [down(15.0, 15.0), moved(18.0, 18.0)]);
        assert!(tools.preview().is_some());
        assert_eq!(
            tools.handle(key(Key::Escape), &map, SCALE),
            ToolOutcome::Preview
        );
        assert_eq!(tools.preview(), None);
        assert_eq!(tools.handle(up(20.0, 20.0), &map, SCALE), ToolOutcome::None);
        assert_eq!(
            tools.handle(key(Key::Escape), &map, SCALE),
            ToolOutcome::Select(None)
        );
    }

    #[test]
    fn a_selection_the_document_no_longer_has_is_forgotten() {
        let regions = regions();
        let mut tools = ToolState::new();
        tools.select(Some(1));
        let fewer = &regions[..1];
        let map = map(fewer);
        assert_eq!(
            tools.handle(key(Key::Delete), &map, SCALE),
            ToolOutcome::None
        );
        assert_eq!(tools.selection(), None);
    }

    #[test]
    fn cursors_say_what_a_press_would_do() {
        let regions = regions();
        let map = map(&regions);
        let mut tools = ToolState::new();
        assert_eq!(tools.cursor(pt(-30.0, -30.0), &map, SCALE), "grab");
        assert_eq!(tools.cursor(pt(15.0, 15.0), &map, SCALE), "move");
        assert_eq!(tools.cursor(pt(0.0, 0.0), &map, SCALE), "pointer");
        tools.set_tool(Tool::Circle);
        assert_eq!(tools.cursor(pt(15.0, 15.0), &map, SCALE), "crosshair");
    }

    #[test]
    fn geometry_helpers_measure_rings_and_segments() {
        let ring = square(0.0, 0.0, 10.0);
        assert!(point_in_ring([5.0, 5.0], &ring));
        assert!(!point_in_ring([15.0, 5.0], &ring));
        assert!(!point_in_ring([5.0, -0.1], &ring));
        let mut clockwise = ring.clone();
        clockwise.reverse();
        assert!(point_in_ring([9.9, 0.1], &clockwise));
        assert!(!point_in_ring([1.0, 1.0], &[]));
        assert_eq!(
            distance_to_segment([5.0, 3.0], [0.0, 0.0], [10.0, 0.0]),
            3.0
        );
        assert_eq!(
            distance_to_segment([13.0, 4.0], [0.0, 0.0], [10.0, 0.0]),
            5.0
        );
        assert_eq!(distance_to_segment([3.0, 4.0], [0.0, 0.0], [0.0, 0.0]), 5.0);
        assert_eq!(distance_to_ring([5.0, 12.0], &ring), 2.0);
        assert_eq!(
            edge_midpoints(&ring),
            vec![[5.0, 0.0], [10.0, 5.0], [5.0, 10.0], [0.0, 5.0]]
        );
        assert!(edge_midpoints(&ring[..2]).is_empty());
    }
}
