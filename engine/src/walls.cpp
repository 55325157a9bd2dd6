#include "pellet/engine/walls.hpp"

#include <sstream>
#include <stdexcept>

namespace pellet {

namespace {
Vec3 unit(const Vec3& v, const char* what)
{
    const double n = norm(v);
    if (!(n > 0.0)) throw std::invalid_argument(std::string(what) + " must be a non-zero vector");
    return v * (1.0 / n);
}
std::string str(const Vec3& v)
{
    std::ostringstream s;
    s << '[' << v.x << ", " << v.y << ", " << v.z << ']';
    return s.str();
}
} // namespace

PlaneWall::PlaneWall(const Vec3& point, const Vec3& normal, std::uint16_t material)
    : Wall(material), mPoint(point), mNormal(unit(normal, "plane normal"))
{
}

std::string PlaneWall::describe() const { return "plane through " + str(mPoint) + " normal " + str(mNormal); }

CylinderWall::CylinderWall(const Vec3& axisPoint, const Vec3& axis, double radius, std::uint16_t material, double sMin,
                           double sMax)
    : Wall(material), mAxisPoint(axisPoint), mAxis(unit(axis, "cylinder axis")), mRadius(radius), mSMin(sMin),
      mSMax(sMax)
{
}

std::string CylinderWall::describe() const
{
    std::ostringstream s;
    s << "cylinder radius " << mRadius << " m about " << str(mAxisPoint) << " along " << str(mAxis);
    return s.str();
}

} // namespace pellet
