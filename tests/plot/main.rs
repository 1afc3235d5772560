//! Plots (feature `plot`): each kind of plot produces an SVG that holds the series, labels and
//! marks asked for, in distinguishable styles, with clean tick labels; bad input is an error
//! that names it. The pictures themselves are looked at by eye (the examples write them).

mod errors;
mod frequency;
mod lines;
mod roots;
mod svg;
