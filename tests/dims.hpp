// The two dimensions every engine test body runs in.
#pragma once
#include <boost/mpl/list.hpp>

template <int D>
struct DimTag {
  static constexpr int value = D;
};
using Dims = boost::mpl::list<DimTag<2>, DimTag<3>>;
